"""JVRC-1 under real dynamics: MuJoCo model, whole-body inverse-dynamics QP, balance, pushes, study.

* :mod:`.model`: the MuJoCo model built at run time from the URDF, and its map to Pinocchio;
* :mod:`.wbc`: the whole-body inverse-dynamics QP (Pinocchio + qpsolvers);
* :mod:`.balance`: the point-mass controller (vhip or the DCM peer) on actuation-aware limits;
* :mod:`.simulate`: one run (settle, push, recover) and its metrics;
* :mod:`.study`: the push-limit bisection;
* :mod:`.command`: ``vhip humanoid --physics``.

Heavy modules are imported inside functions only.
"""
