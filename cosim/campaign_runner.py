"""Running a campaign: executors (in-process, local process pool, Dask) and a resumable store.

Layout of a campaign directory ``DIR``::

    DIR/campaign.yaml            the campaign file as given
    DIR/campaign.json            name, run ids in order, axes, success criterion
    DIR/runs/<run_id>.json       one finished run (written to a temporary file, then renamed)
    DIR/timeseries/<run_id>.parquet   its time series, only with ``keep_timeseries``
    DIR/results.parquet          one row per finished run of the campaign (rebuilt atomically)
    DIR/summary.csv, .md, envelope.csv, figures/envelope.png   see cosim.campaign_summary

A run file exists only once its run is complete, so a campaign killed at any moment loses at
most the runs in flight; rerunning the same command reads ``runs/``, skips every run id found
there and runs the others. A run that fails with an :class:`~aircraft.errors.FtacError` (e.g.
its plant cannot trim) or departs is a result and is recorded; any other exception in a run is a
bug: it is reported, nothing is recorded for that run (a rerun retries it) and the campaign goes
on. Every run builds its own controller and plant inside its worker (JSBSim instances do not
pickle). Results are written by the coordinating process only, so Dask workers on other machines
need no shared file system.
"""

from __future__ import annotations

import io
import json
import math
import os
import sys
import time
import traceback
import uuid
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from aircraft.errors import FtacError
from cosim.campaign import Campaign, RunSpec
from cosim.campaign_summary import evaluate_recovery, is_recovered
from cosim.metrics import METRIC_KEYS
from cosim.run_output import json_safe
from cosim.scenario import Scenario

__all__ = [
    "CAMPAIGN_JSON",
    "CAMPAIGN_YAML",
    "RESULTS_PARQUET",
    "RUNS_DIR",
    "STATUSES",
    "TAIL_STEP_S",
    "TIMESERIES_DIR",
    "CampaignAborted",
    "CampaignReport",
    "ResultStore",
    "RunTask",
    "execute_run",
    "iter_outcomes",
    "require_dask",
    "run_campaign",
    "theta_error_tail",
]

CAMPAIGN_YAML = "campaign.yaml"
CAMPAIGN_JSON = "campaign.json"
RUNS_DIR = "runs"
TIMESERIES_DIR = "timeseries"
RESULTS_PARQUET = "results.parquet"
# ok: ran to the end; departed: stopped at a departure; failed: FtacError (e.g. trim failure).
STATUSES: tuple[str, ...] = ("ok", "departed", "failed")
_CRASHED = "crashed"  # a bug in a run: reported, never recorded
# Resolution of the recorded post-fault error envelope (see theta_error_tail), s.
TAIL_STEP_S = 0.1
_FIXED_COLUMNS = ("run_id", "index", "campaign", "base", "controller", "plant", "seed")
_RESULT_COLUMNS = (
    "status",
    "error",
    "recovered",
    "theta_recovery_s",
    "recovery_from_s",
)
_MARKER_KEY = "ftac_campaign"


class CampaignAborted(FtacError):
    """The campaign could not go on (a worker died, the Dask cluster went away); the runs
    recorded so far are kept and a rerun resumes."""


@dataclass(frozen=True)
class RunTask:
    """What a worker needs to run one campaign run (plain, picklable data)."""

    run_id: str
    scenario: Scenario
    controller: str
    recovery_from_s: float
    keep_timeseries: bool = False


def theta_error_tail(
    t_s: np.ndarray, theta_error_deg: np.ndarray, from_s: float, step_s: float = TAIL_STEP_S
) -> list[float]:
    """The largest |theta error| still to come, sampled every ``step_s`` from ``from_s``.

    Parameters
    ----------
    t_s : numpy.ndarray, shape (n,)
        Sample times, s.
    theta_error_deg : numpy.ndarray, shape (n,)
        theta - theta_cmd at those times, deg.
    from_s : float
        Start of the record (the first fault onset), s.
    step_s : float
        Spacing of the record, s.

    Returns
    -------
    list of float
        Entry ``k`` is ``max |error(t)|`` over the samples with ``t >= from_s + k * step_s``
        (non-increasing in ``k``). The error is inside a band ``b`` for good from
        ``from_s + k * step_s`` on exactly when entry ``k <= b``, so any band and delay can be
        judged later without the time series.
    """
    after = t_s >= from_s - 1e-9
    t = t_s[after]
    err = np.abs(theta_error_deg[after])
    if t.size == 0:
        return []
    # NaN marks a broken record: it must never look recovered.
    err = np.where(np.isfinite(err), err, np.inf)
    suffix_max = np.maximum.accumulate(err[::-1])[::-1]
    k_max = math.floor((t[-1] - from_s) / step_s + 1e-9)
    grid = from_s + step_s * np.arange(k_max + 1)
    idx = np.searchsorted(t, grid - 1e-9)
    idx = idx[idx < t.size]
    return [float(v) for v in suffix_max[idx]]


def execute_run(task: RunTask) -> dict[str, Any]:
    """Run one campaign run in this process and return its outcome (the worker function).

    Parameters
    ----------
    task : RunTask

    Returns
    -------
    dict
        ``status`` (one of :data:`STATUSES`, or ``crashed`` for an unexpected exception),
        ``error`` (one line or None), ``metrics``, departure fields, ``wall_time_s``,
        ``trim``, the post-fault error record ``theta_error_tail_deg`` with ``tail_from_s`` and
        ``tail_step_s``, and ``timeseries_parquet`` (bytes, or None).
    """
    os.environ.setdefault("JSBSIM_DEBUG", "0")  # before the first FGFDMExec in this process
    out: dict[str, Any] = {
        "run_id": task.run_id,
        "status": "failed",
        "error": None,
        "metrics": {},
        "departed": False,
        "departure_reason": None,
        "departure_time_s": None,
        "wall_time_s": None,
        "n_logged": 0,
        "trim": None,
        "theta_error_tail_deg": [],
        "tail_from_s": float(task.recovery_from_s),
        "tail_step_s": TAIL_STEP_S,
        "timeseries_parquet": None,
    }
    started = time.perf_counter()
    try:
        from cosim.loop import simulate

        result = simulate(task.scenario, task.controller)
        cols = result.columns
        out["metrics"] = json_safe(dict(result.metrics))
        out["departed"] = bool(result.departed)
        out["departure_reason"] = result.departure_reason
        out["departure_time_s"] = result.departure_time_s
        out["n_logged"] = int(cols["t_s"].size)
        out["trim"] = result.trim.to_json_dict()
        out["theta_error_tail_deg"] = theta_error_tail(
            cols["t_s"], cols["theta_deg"] - cols["theta_cmd_deg"], task.recovery_from_s
        )
        out["status"] = "departed" if result.departed else "ok"
        if task.keep_timeseries:
            buf = io.BytesIO()
            result.to_dataframe().to_parquet(buf, index=False)
            out["timeseries_parquet"] = buf.getvalue()
    except FtacError as exc:
        out["status"] = "failed"
        out["error"] = " ".join(str(exc).split()) or type(exc).__name__
    except Exception as exc:  # a bug: reported by the coordinator, not recorded
        out["status"] = _CRASHED
        last = traceback.format_exception_only(type(exc), exc)[-1]
        out["error"] = " ".join(last.split())
        out["traceback"] = traceback.format_exc()
    out["wall_time_s"] = time.perf_counter() - started
    return out


# --------------------------------------------------------------------------------------------
# Executors: each yields (task, outcome) as runs finish, in completion order.


def _iter_serial(tasks: Sequence[RunTask]) -> Iterator[tuple[RunTask, dict[str, Any]]]:
    for task in tasks:
        yield task, execute_run(task)


def _iter_pool(tasks: Sequence[RunTask], workers: int) -> Iterator[tuple[RunTask, dict[str, Any]]]:
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    # spawn: a fresh interpreter per worker, so no JSBSim or thread state is inherited.
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context)
    futures = {}
    try:
        futures = {pool.submit(execute_run, t): t for t in tasks}
        for fut in as_completed(futures):
            yield futures[fut], fut.result()
    except BrokenProcessPool:
        raise CampaignAborted(
            "a worker process died (killed, or out of memory); the runs finished so far are "
            "kept: rerun the same command to resume"
        ) from None
    finally:
        # Also on Ctrl-C or a closed generator: drop queued runs, do not wait for them.
        pool.shutdown(wait=False, cancel_futures=True)


def require_dask() -> Any:
    """Import ``dask.distributed`` or raise a one-line :class:`FtacError` saying how to get it."""
    try:
        import dask.distributed as dd
    except ImportError:
        raise FtacError(
            "--dask: the optional Dask backend is not installed; "
            "install it with: pip install 'ftac[dask]'"
        ) from None
    return dd


def _iter_dask(
    tasks: Sequence[RunTask], workers: int, address: str
) -> Iterator[tuple[RunTask, dict[str, Any]]]:
    dd = require_dask()
    cluster = None
    if address == "local":
        # No dashboard: a fixed port would clash with other users of the machine.
        cluster = dd.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = dd.Client(cluster)
    else:
        try:
            client = dd.Client(address, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise FtacError(f"--dask: cannot connect to {address!r} ({exc})") from None
    try:
        keys = [f"ftac-run-{t.run_id}-{uuid.uuid4().hex[:8]}" for t in tasks]
        futures = client.map(execute_run, list(tasks), key=keys, pure=False)
        by_key = {f.key: t for f, t in zip(futures, tasks, strict=True)}
        for fut in dd.as_completed(futures):
            try:
                outcome = fut.result()
            except Exception as exc:  # execute_run catches its own errors: this is the cluster
                raise CampaignAborted(
                    f"Dask: {type(exc).__name__}: {' '.join(str(exc).split())}; the runs "
                    "finished so far are kept: rerun the same command to resume"
                ) from None
            yield by_key[fut.key], outcome
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def iter_outcomes(
    tasks: Sequence[RunTask], *, workers: int = 1, dask_address: str | None = None
) -> Iterator[tuple[RunTask, dict[str, Any]]]:
    """Run ``tasks`` and yield ``(task, outcome)`` as each finishes.

    Parameters
    ----------
    tasks : sequence of RunTask
    workers : int
        Parallel runs. 1 without Dask runs in this process; more uses a process pool
        (``spawn`` context). With Dask ``local``, the number of worker processes.
    dask_address : str, optional
        ``"local"`` for a :class:`dask.distributed.LocalCluster`, or a scheduler address.
    """
    if workers < 1:
        raise FtacError(f"--workers: must be at least 1, got {workers}")
    if not tasks:
        return iter(())
    if dask_address is not None:
        return _iter_dask(tasks, workers, dask_address)
    if workers == 1:
        return _iter_serial(tasks)
    return _iter_pool(tasks, workers)


# --------------------------------------------------------------------------------------------
# Result store


def _write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to a temporary sibling of ``path`` and rename it into place."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _json_bytes(data: Any) -> bytes:
    return (json.dumps(json_safe(data), indent=1, allow_nan=False) + "\n").encode("utf-8")


class ResultStore:
    """The campaign directory: per-run files, the marker file and ``results.parquet``.

    Parameters
    ----------
    out_dir : str or Path
        The campaign directory.
    """

    def __init__(self, out_dir: str | Path) -> None:
        self.out_dir = Path(out_dir)
        self.runs_dir = self.out_dir / RUNS_DIR
        self.timeseries_dir = self.out_dir / TIMESERIES_DIR

    def check(self, campaign: Campaign) -> None:
        """Refuse (before anything is written) a ``DIR`` that is a file, or a non-empty
        directory that is not a directory of this campaign."""
        d = self.out_dir
        if d.exists() or d.is_symlink():
            if not d.is_dir():
                raise FtacError(f"{d}: output path exists and is not a directory")
            marker = d / CAMPAIGN_JSON
            if marker.is_file():
                try:
                    info = json.loads(marker.read_text(encoding="utf-8"))
                    name = info.get(_MARKER_KEY)
                except (OSError, ValueError, AttributeError):
                    name = None
                if name != campaign.name:
                    raise FtacError(
                        f"{d}: holds campaign {name!r}, not {campaign.name!r}; choose another --out"
                    )
            elif any(d.iterdir()):
                raise FtacError(
                    f"{d}: output directory exists and is not a campaign directory; "
                    "refusing to write into it (choose another --out)"
                )

    def prepare(self, campaign: Campaign) -> None:
        """Create the directory, write ``campaign.yaml`` and ``campaign.json``, and remove
        temporary files a killed earlier invocation may have left."""
        self.check(campaign)
        self.runs_dir.mkdir(parents=True, exist_ok=True)
        for folder in (self.runs_dir, self.timeseries_dir, self.out_dir):
            if folder.is_dir():
                for stray in folder.glob(".*.tmp-*"):
                    stray.unlink(missing_ok=True)
        if campaign.text:
            _write_atomic(self.out_dir / CAMPAIGN_YAML, campaign.text.encode("utf-8"))
        info = {
            _MARKER_KEY: campaign.name,
            "description": campaign.description,
            "source": campaign.source,
            "n_runs": len(campaign.runs),
            "params": list(campaign.param_names),
            "axes": [
                {"name": a.name, "kind": a.kind, "path": ".".join(a.path)} for a in campaign.axes
            ],
            "success": {
                "theta_band_deg": campaign.success.theta_band_deg,
                "within_s": campaign.success.within_s,
            },
            "envelope": {"x": campaign.envelope.x, "bins": campaign.envelope.bins},
            "run_ids": list(campaign.run_ids),
        }
        _write_atomic(self.out_dir / CAMPAIGN_JSON, _json_bytes(info))

    def read_record(self, run_id: str) -> dict[str, Any] | None:
        """The stored record of ``run_id``, or None when missing or unreadable."""
        path = self.runs_dir / f"{run_id}.json"
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if not isinstance(data, dict) or data.get("run_id") != run_id:
            return None
        if data.get("status") not in STATUSES:
            return None
        return data

    def finished(self, run_ids: Iterable[str]) -> dict[str, dict[str, Any]]:
        """Records of those ``run_ids`` that are complete on disk."""
        present = (
            {p.stem for p in self.runs_dir.glob("*.json")} if self.runs_dir.is_dir() else set()
        )
        out = {}
        for rid in run_ids:
            if rid in present:
                rec = self.read_record(rid)
                if rec is not None:
                    out[rid] = rec
        return out

    def write(self, spec: RunSpec, outcome: dict[str, Any], campaign: Campaign) -> dict[str, Any]:
        """Record one finished run (time series first: the JSON file marks completion)."""
        from cosim.scenario_file import scenario_to_dict

        blob = outcome.get("timeseries_parquet")
        if blob:
            self.timeseries_dir.mkdir(exist_ok=True)
            _write_atomic(self.timeseries_dir / f"{spec.run_id}.parquet", blob)
        record = {k: v for k, v in outcome.items() if k not in ("timeseries_parquet", "traceback")}
        record.update(
            {
                "campaign": campaign.name,
                "index": spec.index,
                "base": spec.base,
                "base_file": spec.base_file,
                "controller": spec.controller,
                "plant": spec.plant,
                "seed": spec.seed,
                "params": dict(spec.params),
                "recovery_from_s": spec.recovery_from_s,
                "scenario": scenario_to_dict(spec.scenario),
            }
        )
        _write_atomic(self.runs_dir / f"{spec.run_id}.json", _json_bytes(record))
        return record

    def rebuild(self, campaign: Campaign) -> pd.DataFrame:
        """Rebuild ``results.parquet`` from the run files of this campaign; return it.

        One row per finished run, in campaign order; run files of run ids that are not in
        the campaign (an edited campaign file) are left on disk and out of the table.
        """
        records = self.finished(campaign.run_ids)
        table = results_frame(campaign, records)
        buf = io.BytesIO()
        table.to_parquet(buf, index=False)
        _write_atomic(self.out_dir / RESULTS_PARQUET, buf.getvalue())
        return table


def _param_column(name: str) -> str:
    # A swept path never shadows a result column (controller, plant and seed equal theirs).
    taken = set(_FIXED_COLUMNS) | set(_RESULT_COLUMNS) | set(METRIC_KEYS) | {"wall_time_s"}
    if name in ("controller", "plant", "seed"):
        return name
    return f"param.{name}" if name in taken else name


def _cell(value: Any) -> Any:
    """A parameter value as one Parquet cell: scalars as they are, structures as JSON text."""
    if isinstance(value, dict | list):
        return json.dumps(value, sort_keys=True, separators=(",", ":"))
    return value


def results_frame(campaign: Campaign, records: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """The results table: one row per recorded run of ``campaign``, in campaign order.

    Columns: run_id, index, campaign, base, the swept parameters (named by axis; a value that
    is a mapping or list as JSON text), controller, plant, seed, status, error, recovered,
    theta_recovery_s, recovery_from_s, every metric of :data:`cosim.metrics.METRIC_KEYS` not
    already listed, wall_time_s.
    """
    params = [p for p in campaign.param_names if p not in ("controller", "plant", "seed")]
    metric_cols = [k for k in METRIC_KEYS if k not in (*_FIXED_COLUMNS, "scenario")]
    columns = [
        "run_id", "index", "campaign", "base", *(_param_column(p) for p in params),
        "controller", "plant", "seed", *_RESULT_COLUMNS, *metric_cols, "wall_time_s",
    ]  # fmt: skip
    rows = []
    band = campaign.success.theta_band_deg
    within = campaign.success.within_s
    for spec in campaign.runs:
        rec = records.get(spec.run_id)
        if rec is None:
            continue
        row: dict[str, Any] = {
            "run_id": spec.run_id,
            "index": spec.index,
            "campaign": campaign.name,
            "base": spec.base,
            "controller": spec.controller,
            "plant": spec.plant,
            "seed": spec.seed,
        }
        for p in params:
            row[_param_column(p)] = _cell(spec.params.get(p))
        status = rec.get("status")
        recovery = None
        if status == "ok":
            recovery = evaluate_recovery(
                rec.get("theta_error_tail_deg") or [],
                float(rec.get("tail_step_s", TAIL_STEP_S)),
                band,
            )
        row["status"] = status
        row["error"] = rec.get("error")
        row["recovered"] = is_recovered(status, recovery, within)
        row["theta_recovery_s"] = recovery
        row["recovery_from_s"] = spec.recovery_from_s
        metrics = rec.get("metrics") or {}
        for k in metric_cols:
            row[k] = metrics.get(k)
        row["departed"] = status == "departed"
        row["departure_reason"] = rec.get("departure_reason")
        row["departure_time_s"] = rec.get("departure_time_s")
        row["wall_time_s"] = rec.get("wall_time_s")
        rows.append(row)
    table = pd.DataFrame(rows, columns=columns)
    # Columns that are numeric or None become float (NaN) so they type the same in every run.
    for col in table.columns:
        if table[col].dtype == object:
            values = table[col].dropna()
            if len(values) and all(
                isinstance(v, int | float) and not isinstance(v, bool) for v in values
            ):
                table[col] = pd.to_numeric(table[col], errors="coerce")
    return table


# --------------------------------------------------------------------------------------------
# Driver


@dataclass
class CampaignReport:
    """What one invocation did. ``crashed`` lists (run_id, one-line error) of runs that hit a
    bug (not recorded: a rerun retries them)."""

    total: int
    skipped: int
    ran: int = 0
    ok: int = 0
    departed: int = 0
    failed: int = 0
    crashed: list[tuple[str, str]] = field(default_factory=list)
    wall_time_s: float = 0.0
    results: pd.DataFrame | None = None

    @property
    def complete(self) -> bool:
        """True when every run of the campaign is recorded."""
        return self.results is not None and len(self.results) == self.total


def run_campaign(
    campaign: Campaign,
    out_dir: str | Path,
    *,
    workers: int = 1,
    dask_address: str | None = None,
    keep_timeseries: bool | None = None,
    progress: bool | None = None,
    on_record: Callable[[RunSpec, dict[str, Any]], None] | None = None,
) -> CampaignReport:
    """Run every run of ``campaign`` not yet recorded in ``out_dir``; rebuild the results.

    Parameters
    ----------
    campaign : Campaign
        From :func:`cosim.campaign.load_campaign`.
    out_dir : str or Path
        The campaign directory (created; reused by a rerun).
    workers : int
        Parallel runs (see :func:`iter_outcomes`).
    dask_address : str, optional
        ``"local"`` or a Dask scheduler address; None for the local process pool.
    keep_timeseries : bool, optional
        Also store each run's time series (default: the campaign file's ``keep_timeseries``).
    progress : bool, optional
        Show a progress bar with ETA on stderr (default: when stderr is a terminal).
    on_record : callable, optional
        Called with ``(spec, record)`` after each run is recorded.

    Returns
    -------
    CampaignReport
        Counts, crashes and the rebuilt results table.
    """
    if workers < 1:
        raise FtacError(f"--workers: must be at least 1, got {workers}")
    if dask_address is not None:
        require_dask()  # before anything is written
    store = ResultStore(out_dir)
    store.check(campaign)
    store.prepare(campaign)
    keep = campaign.keep_timeseries if keep_timeseries is None else bool(keep_timeseries)
    done = store.finished(campaign.run_ids)
    todo = [s for s in campaign.runs if s.run_id not in done]
    report = CampaignReport(total=len(campaign.runs), skipped=len(done))
    by_id = {s.run_id: s for s in campaign.runs}
    tasks = [
        RunTask(
            run_id=s.run_id,
            scenario=s.scenario,
            controller=s.controller,
            recovery_from_s=s.recovery_from_s,
            keep_timeseries=keep,
        )
        for s in todo
    ]
    show = sys.stderr.isatty() if progress is None else progress
    bar = None
    if show:
        from tqdm import tqdm

        bar = tqdm(
            total=report.total, initial=report.skipped, unit="run", desc=campaign.name,
            file=sys.stderr, dynamic_ncols=True,
        )  # fmt: skip
    started = time.perf_counter()
    try:
        for task, outcome in iter_outcomes(tasks, workers=workers, dask_address=dask_address):
            if outcome["status"] == _CRASHED:
                report.crashed.append((task.run_id, str(outcome.get("error"))))
                sys.stderr.write(
                    f"ftac batch: run {task.run_id} crashed (not recorded): "
                    f"{outcome.get('error')}\n"
                )
            else:
                spec = by_id[task.run_id]
                record = store.write(spec, outcome, campaign)
                report.ran += 1
                status = outcome["status"]
                if status == "ok":
                    report.ok += 1
                elif status == "departed":
                    report.departed += 1
                else:
                    report.failed += 1
                if on_record is not None:
                    on_record(spec, record)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        report.wall_time_s = time.perf_counter() - started
        # Also after Ctrl-C: the table then holds every run finished so far.
        report.results = store.rebuild(campaign)
    return report
