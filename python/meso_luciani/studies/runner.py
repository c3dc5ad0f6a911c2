# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What every study shares: the Study protocol, its command line and the pool that runs its
jobs.

A study is a list of jobs (one LAMMPS run each), a function that runs one, and what it makes
of the results: CSVs, pictures and a section of doc/gallery.md.  A study's module defines a
Study (below) and its main() is that study's main(): the one sequence every study follows
(the command line, its committed rows or its runs, the CSVs, the pictures, the section).
run_jobs() runs the jobs so many at a time and reports each; arguments() is the command line
they all take; studies.lammps() the one LAMMPS they launch.
"""

import argparse
import concurrent.futures
import sys
import time

from . import gallery_page, lammps
from ..docs import publish, read_rows, write_rows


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


class Study:
    """One study, as the runner sees it.  A study sets `name` (its section of doc/gallery.md),
    `missing` (whether --missing applies), `seeds` (how many seeds --seeds may cut, or None) and `processes` (jobs in
    processes, not threads: a job that runs LAMMPS through its Python module), and defines:

        options(parser)            its own options, beside the shared ones
        jobs(args, done)           the runs to do; under --missing, `done` are the committed
                                   rows, whose runs are not done again
        run(job)                   one run: its result (self.command, self.env: the LAMMPS
                                   studies.lammps() chose)
        rows(results, done, args)  what its CSVs hold, from the results (default: the rows
                                   `done` and the results)
        read() / write(rows)       its rows from and to its CSVs
        redraw(rows, args)         under --from-csv, the rows with what other studies'
                                   measurements (or an option) change, written where they
                                   changed (default: as read, nothing written)
        partial(args, done)        whether the runs are only part of the study, whose run
                                   time is then its CSV's (default: under --missing)
        draw(rows)                 its pictures
        section(rows, elapsed)     its section's lines; `elapsed` is the run's wall time, or
                                   None for rows from the CSVs
        report(done, total, job, result)   a line after each run (default: a count)

    While it measures, self.args is its parsed command line.  A study with no CSV (its
    section needs its runs) gives its section by running: gallery_section() is then
    rerun_section().
    """

    name = ""
    args = None      # the parsed command line, while it measures
    missing = False
    seeds = None
    processes = False

    def options(self, parser):
        pass

    def jobs(self, args, done):
        raise NotImplementedError

    def run(self, job):
        raise NotImplementedError

    def rows(self, results, done, args):
        return list(done) + list(results)

    def read(self):
        raise NotImplementedError

    def write(self, rows):
        raise NotImplementedError

    def redraw(self, rows, args):
        return rows

    def partial(self, args, done):
        return bool(done)

    def draw(self, rows):
        pass

    def section(self, rows, elapsed):
        raise NotImplementedError

    report = None

    def gallery_section(self):
        """The study's section of doc/gallery.md from its committed CSVs."""
        return self.section(self.read(), None)

    def measure(self, args):
        """(rows, elapsed) of the command line `args`: its committed rows under --from-csv
        (redrawn), else its runs (with the committed rows under --missing), written; elapsed is
        None but for the runs of a whole study."""
        self.args = args
        if args.from_csv:
            return self.redraw(self.read(), args), None
        done = self.read() if getattr(args, "missing", False) else []
        self.command, self.env = lammps()
        start = time.time()
        results = run_jobs(self.run, self.jobs(args, done), args.jobs, self.processes,
                           self.report)
        rows = self.rows(results, done, args)
        elapsed = time.time() - start
        self.write(rows)
        return rows, None if self.partial(args, done) else elapsed

    def parse(self, argv=None):
        """The command line, described by the study's module docstring."""
        doc = sys.modules[type(self).__module__].__doc__ or ""
        parser = arguments(doc, self.missing, self.seeds)
        self.options(parser)
        return parser.parse_args(argv)

    def main(self, argv=None):
        """The study's command line: measure, draw, and publish its section."""
        args = self.parse(argv)
        rows, elapsed = self.measure(args)
        self.draw(rows)
        publish(self.section(rows, elapsed), args.gallery, self.name)

    def rerun_section(self, argv=()):
        """Its section from runs (the command line `argv`), its pictures drawn, no page
        written."""
        rows, elapsed = self.measure(self.parse(list(argv)))
        self.draw(rows)
        return self.section(rows, elapsed)


class CsvStudy(Study):
    """A study whose rows are those of one CSV, one row a run, drawn and written up by two
    functions of its module.  It sets `csv` (the path), `columns` (their order), `text` (the
    columns read back as strings; the others are numbers), `keys` (the columns that name a
    run's point), `seed_values` (its seeds, which --seeds cuts), `drawing` and `writing` (its
    module's draw(rows) and gallery_lines(rows, elapsed)), and defines points() (every point,
    a tuple of the `keys`' values).  A job is a point and a seed: (point..., seed).  A run
    gives one row, or with `rows_per_run` a list of them (a frame, a size a row)."""
    csv, columns, text, keys, seed_values = None, (), (), (), ()
    drawing = writing = None
    rows_per_run = False

    @property
    def seeds(self):
        return len(self.seed_values)

    def points(self):
        raise NotImplementedError

    def jobs(self, args, done):
        """Every point over the first --seeds seeds, but the (point, seed) of a row in `done`."""
        skip = {tuple(r[k] for k in self.keys) + (int(r["seed"]),) for r in done}
        return [tuple(p) + (s,) for p in self.points() for s in self.seed_values[:args.seeds]
                if tuple(p) + (s,) not in skip]

    def read(self):
        return read_rows(self.csv, text=self.text)

    def write(self, rows):
        write_rows(self.csv, self.columns, rows)

    def rows(self, results, done, args):
        if self.rows_per_run:
            results = [row for rows in results for row in rows]
        return list(done) + list(results)

    def draw(self, rows):
        self.drawing(rows)

    def section(self, rows, elapsed):
        return self.writing(rows, elapsed)
