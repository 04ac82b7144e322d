"""Fixed-step FMI 2.0 co-simulation of the hexapod plant and controller FMUs.

Main entry points:

* :func:`run_cosimulation` / :class:`Master` -- the Jacobi co-simulation master on fmpy's
  ``FMU2Slave`` (:mod:`hexapod_cosim.master`);
* :class:`Fmu` -- one FMU with typed, status-checked FMI calls and a message-collecting logger
  (:mod:`hexapod_cosim.fmu`);
* :func:`load_table` -- connection tables (:mod:`hexapod_cosim.connections`; the hexapod pair's
  table is :data:`HEXAPOD_TABLE`);
* :func:`load_scenario` / :func:`run_scenario` -- scenario files (:mod:`hexapod_cosim.scenario`);
* :func:`run_jobs` -- many runs in this process or on Dask, a local or an existing cluster
  (:mod:`hexapod_cosim.runner`, the one runner of the report and the sweeps);
* sweeps over grids and random draws of parameters, with replicates: :mod:`hexapod_cosim.sweep`,
  their results table :mod:`hexapod_cosim.results` and plots :mod:`hexapod_cosim.sweepplots`;
* the Sec. 5 report: :mod:`hexapod_cosim.report` (runs, figures of :mod:`hexapod_cosim.figures`,
  tracking errors of :mod:`hexapod_cosim.metrics`, the paper's claims of
  :mod:`hexapod_cosim.claims`);
* :func:`read_csv` / :func:`write_csv` -- the result table (:mod:`hexapod_cosim.table`);
* :func:`plot_result` -- PNG plots (:mod:`hexapod_cosim.plot`);
* ``python -m hexapod_cosim {run,plot,report,sweep,info,ssp}`` -- the command line (:mod:`hexapod_cosim.cli`).

All quantities are SI: s, m, rad, m/s, rad/s, N, A.
"""

from .connections import HEXAPOD_TABLE, Connection, ConnectionTable, load_table, parse_table, validate
from .errors import ConfigError, CosimError, HexapodCosimError, LogMessage
from .fmu import Fmu
from .master import CosimResult, Master, run_cosimulation
from .quantize import Quantization
from .runner import Job, Outcome, run_jobs
from .scenario import Scenario, load_scenario, run_scenario
from .table import read_csv, write_csv


def plot_result(*args, **kwargs):
    """See :func:`hexapod_cosim.plot.plot_result` (imports matplotlib only when called)."""
    from .plot import plot_result as _plot

    return _plot(*args, **kwargs)


__all__ = [
    "HEXAPOD_TABLE",
    "Connection",
    "ConnectionTable",
    "load_table",
    "parse_table",
    "validate",
    "ConfigError",
    "CosimError",
    "HexapodCosimError",
    "LogMessage",
    "Fmu",
    "CosimResult",
    "Master",
    "run_cosimulation",
    "Quantization",
    "Scenario",
    "load_scenario",
    "run_scenario",
    "Job",
    "Outcome",
    "run_jobs",
    "read_csv",
    "write_csv",
    "plot_result",
]
__version__ = "0.1.0"
