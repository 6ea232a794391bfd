"""Peer balance controllers behind the same :class:`~vhip.control.Controller` contract.

Each returns :class:`~vhip.control.Controls` (CoP on the contact surface,
stiffness within its bounds), so that :func:`vhip.simulate` and the
comparisons run them like vhip's own:

* :class:`CapturePointController`: LIPM capture-point feedback at constant
  height (Sugihara 2009; Morisawa et al. 2012);
* :class:`DCMController`: 3D DCM / VRP proportional feedback (Englsberger,
  Ott and Albu-Schaeffer, T-RO 2015);
* :class:`KoolenController`: the 2D height-variation controller of Koolen,
  Posa and Tedrake (Humanoids 2016), in closed form;
* :class:`LinearFeedbackController`: the VHIP linear feedback of Caron (ICRA
  2020), pole placement of the 4D DCM as a small QP.
"""

from .base import HEIGHT_GAINS, PeerController
from .capture_point import CapturePointController
from .dcm import DCMController
from .koolen import KoolenController
from .linear_feedback import LinearFeedbackController

__all__ = [
    "HEIGHT_GAINS",
    "CapturePointController",
    "DCMController",
    "KoolenController",
    "LinearFeedbackController",
    "PeerController",
]
