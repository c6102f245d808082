"""Reconstruction of the paper's unknown inputs: calibration against its published numbers.

The paper publishes the outcome of its design (h = 1.07 m and ζ_D = 8.8 % from Fig. 10; the
retrofitted peaks of Figs 12 and 13a) but not every input behind it: the auxiliary beam's section
A(h), I(h) is a drawing (Fig. 2) and a phrase ("two pre-stressed, identical concrete I members"),
and the dampers' thickness and places appear only in the drawing of its Fig. 11. This package
names those unknowns, predicts the published numbers from them with vedlib, and fits them by
least squares, so that a reader sees which published number pins which unknown and how far the
paper's numbers are from each other under the model.

* `Unknowns`: the calibrated quantities, as scale factors and exponent shifts of a real section
  family (``data/sections/``) and the damper layer thickness (and, as a hypothesis beyond the
  paper's text, other dampers for its second design).
* `admissible_ranges`, `shape_range`, `checked_heights`: what a girder of a real family may be
  (growth and shape I/(A h²) within the span of four real families at every tabulated height);
  `at_bound`: whether a value sits at a bound of its range (within `AT_BOUND` of its span).
* `ScaledFamily`: the section family A(h), I(h) of a set of unknowns (Eq. 24 with the scaled
  family); `ScaledFamily.tabulated` gives an exact `vedlib.sections.SectionFamily` of it.
* `Target`, `PAPER_TARGETS`: the published numbers and how vedlib computes each of them.
* `predict`, `residuals`, `fit`, `elasticities`: the model, the misfit and its sensitivities.
* `locked_pair`, `limits`: the two bounds of the retrofitted deck, dampers rigid (the beams
  locked together) and dampers absent (the bare deck), in closed form.
* `load`: the stored calibration of ``data/calibrations/`` (what was fitted to what);
  `fit_starts`: the starts its fit ran from; `UNMATCHED`: the misfit its files call unmatched.

A package, one module a concept: `unknowns` (the unknowns and their section family),
`admissible` (their admissible ranges), `fitting` (targets, prediction, misfit, fit),
`limit_cases` (the locked and free bounds), `calibrations` (the stored calibrations and their
files); ``python -m vedlib.paper.reconstruct`` runs the fit (`vedlib.paper.reconstruct.__main__`).
"""
from __future__ import annotations

from .admissible import (AT_BOUND, DESIGN_HEIGHTS, MIN_SHAPE_EFFICIENCY, REAL_FAMILIES,
                         THICKNESS_RANGE, admissible_ranges, at_bound, checked_heights,
                         shape_efficiency, shape_range)
from .calibrations import UNMATCHED, Calibration, fit_starts, load, records
from .fitting import (PAPER_TARGETS, Fit, Rules, Setting, Solver, Target, elasticities, fit,
                      paper_setting, predict, residuals, shape_penalties)
from .limit_cases import Limits, limits, locked_pair
from .unknowns import (PARAMETERS, REDESIGN_PARAMETERS, REFERENCE_HEIGHT, ScaledFamily, Unknowns,
                       build_retrofit, equivalent_unknowns)

__all__ = ["Unknowns", "ScaledFamily", "Target", "PAPER_TARGETS", "predict", "residuals",
           "fit", "Fit", "elasticities", "locked_pair", "Limits", "limits", "Calibration",
           "load", "PARAMETERS", "admissible_ranges", "REAL_FAMILIES", "THICKNESS_RANGE",
           "shape_efficiency", "MIN_SHAPE_EFFICIENCY", "build_retrofit", "Setting",
           "paper_setting", "records", "equivalent_unknowns", "REFERENCE_HEIGHT",
           "REDESIGN_PARAMETERS", "DESIGN_HEIGHTS", "checked_heights", "shape_range",
           "shape_penalties", "Rules", "Solver", "AT_BOUND", "at_bound", "UNMATCHED",
           "fit_starts"]
