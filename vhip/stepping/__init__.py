"""Stepping: exact one-step capture of the VHIP, foothold choice and walking (issue 13).

The one-step model of Caron, Escande, Lanari and Mallein (T-RO 2019) is in
:mod:`vhip.stepping.model`; the exact verdicts in :mod:`vhip.stepping.verdict`.
"""
