"""Cross-version regression testing: DiffEKBs over two runs' EKBs (black-box side: runs only).

>>> from exploreai.diff import diff
>>> report = diff("runs/v1", "runs/v2")
>>> report.frame()          # one row per regression
>>> report.exit_code        # 0 nothing regressed, 1 something did
"""

from .classify import Finding, diff_runs
from .policy import REGRESSION_CATEGORIES, Tolerance
from .report import DIFF_FORMAT, DIFF_PRESETS, DiffReport, diff
from .traces import RunEvidence, SideView, TraceEvidence, read_run

__all__ = ["diff", "diff_runs", "DiffReport", "Finding", "Tolerance", "REGRESSION_CATEGORIES", "DIFF_FORMAT",
           "DIFF_PRESETS", "RunEvidence", "TraceEvidence", "SideView", "read_run"]
