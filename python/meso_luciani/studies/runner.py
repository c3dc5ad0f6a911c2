# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What every study shares: its command line and the pool that runs its jobs.

A study is a list of jobs (one LAMMPS run each), a function that runs one, and what it makes
of the results: CSVs, pictures and a section of doc/gallery.md.  run_jobs() runs the jobs so
many at a time and reports each; arguments() is the command line they all take.
"""

import argparse
import concurrent.futures

from . import gallery_page


def arguments(doc, missing=False, seeds=None):
    """The command line every study shares (a study adds its own options to what this
    returns): --from-csv redraws from the committed CSVs, --jobs runs so many LAMMPS at once,
    --gallery names the page the section goes in ('' for none); with `missing`, --missing runs
    only the jobs its CSV does not have yet; with `seeds` (the study's number of seeds),
    --seeds runs fewer."""
    parser = argparse.ArgumentParser(description=" ".join(doc.split("\n\n")[0].split()))
    parser.add_argument("--from-csv", action="store_true",
                        help="redraw from the committed CSVs, no runs")
    parser.add_argument("--jobs", type=int, default=2, help="LAMMPS runs at a time")
    parser.add_argument("--gallery", default=gallery_page(),
                        help="the page that gets the study's section ('' for none)")
    if missing:
        parser.add_argument("--missing", action="store_true",
                            help="run only the jobs the CSV does not have yet, and add them")
    if seeds:
        parser.add_argument("--seeds", type=int, default=seeds,
                            help=f"run the first SEEDS of the study's {seeds} seeds")
    return parser


def run_jobs(function, jobs, workers, processes=False, report=None):
    """[function(job) for job in jobs], `workers` at a time: in threads (a job that starts
    LAMMPS as a subprocess) or, with `processes`, in processes (a job that runs LAMMPS in
    this process through its Python module, which one process can hold only one of at a
    time).  report(done, total, job, result) after each, in the jobs' order.  A job that fails
    cancels those not started and raises at once, not after the others.  Without `report`,
    each result is counted on the standard output."""
    jobs = list(jobs)
    executor = (concurrent.futures.ProcessPoolExecutor if processes
                else concurrent.futures.ThreadPoolExecutor)
    results = []
    with executor(max(1, workers)) as pool:
        futures = [pool.submit(function, job) for job in jobs]
        try:
            for job, future in zip(jobs, futures):
                results.append(future.result())
                if report:
                    report(len(results), len(jobs), job, results[-1])
                else:
                    print(f"{len(results)}/{len(jobs)} runs done", flush=True)
        except BaseException:
            pool.shutdown(cancel_futures=True)
            raise
    return results


def collect(args, read, run_all, write, redraw=None):
    """The rows a study draws, and the wall time of the run that made them: with --from-csv
    its committed rows (`redraw` recomputes what other studies' measurements change, and the
    rows are written again); else those run_all(jobs, done) returns, written, where `done`
    are the committed rows under --missing (whose run time is then the CSV's: None)."""
    if args.from_csv:
        rows = read()
        if redraw:
            rows = redraw(rows)
            write(rows)
        return rows, None
    done = read() if getattr(args, "missing", False) else ()
    rows, elapsed = run_all(args.jobs, done)
    write(rows)
    return rows, None if done else elapsed
