# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""meso_luciani.studies: the registry, `python -m meso_luciani.studies`, and the runner every
study's jobs go through (run_jobs), on jobs whose results are known."""

import os
import subprocess
import sys
import threading
import time

import pytest

from conftest import ROOT, version_independent
from meso_luciani import studies
from meso_luciani.studies.runner import Study, arguments, run_jobs

pytestmark = version_independent


def square(x):
    """A job for the process pool (a module-level function: it is pickled)."""
    return os.getpid(), x * x


def test_results_come_back_in_the_jobs_order_whatever_order_they_finish_in():
    """The later jobs finish first here; run_jobs still returns job order and reports each in
    that order.  Fails if results were collected as completed."""
    reported = []
    results = run_jobs(lambda d: (time.sleep(d), d)[1], [0.3, 0.2, 0.1, 0.0], 4,
                       report=lambda done, total, job, result: reported.append((done, total, job)))
    assert results == [0.3, 0.2, 0.1, 0.0]
    assert reported == [(1, 4, 0.3), (2, 4, 0.2), (3, 4, 0.1), (4, 4, 0.0)]


def test_workers_bound_the_jobs_running_at_once():
    """Never more than `workers` jobs at a time (each LAMMPS takes a core)."""
    running, peak, lock = [0], [0], threading.Lock()

    def job(_):
        with lock:
            running[0] += 1
            peak[0] = max(peak[0], running[0])
        time.sleep(0.05)
        with lock:
            running[0] -= 1
    run_jobs(job, range(8), 2)
    assert peak[0] == 2


def test_a_failed_job_raises_and_the_jobs_not_started_are_cancelled():
    """The first failure surfaces at once: with one worker, at most the job the worker took
    while the failure came back runs after it, not the remaining ones.  Fails if run_jobs
    waited for every job before raising."""
    ran = []

    def job(n):
        ran.append(n)
        time.sleep(0.05)   # a run takes time: the failure comes back before the rest ran
        if n == 1:
            raise RuntimeError("run 1 failed")
        return n
    with pytest.raises(RuntimeError, match="run 1 failed"):
        run_jobs(job, range(20), 1)
    assert ran[:2] == [0, 1] and len(ran) <= 3, ran


def test_processes_run_jobs_in_other_processes():
    """processes=True: each job in a worker process (LAMMPS's Python module holds one LAMMPS
    per process), not in this one."""
    results = run_jobs(square, [1, 2, 3], 2, processes=True)
    assert [r for _, r in results] == [1, 4, 9]
    assert all(pid != os.getpid() for pid, _ in results)


def test_every_registered_study_imports_and_runs_from_the_command_line():
    """Each registry entry names a module whose STUDY is a runner.Study (its main() that
    study's) and an examples/ folder that exists; `python -m meso_luciani.studies` lists them
    all and NAME --help reaches the study's own options."""
    for name, (module_name, scene, _) in studies.REGISTRY.items():
        module = studies.module(name)
        assert isinstance(module.STUDY, Study) and module.main == module.STUDY.main, name
        assert studies.scene_folder(scene).is_dir(), scene
    env = dict(os.environ, PYTHONPATH=str(ROOT / "python"))
    listing = subprocess.run([sys.executable, "-m", "meso_luciani.studies"], env=env,
                             capture_output=True, text=True, check=True).stdout
    assert all(f"  {name} " in listing for name in studies.REGISTRY)
    helped = subprocess.run([sys.executable, "-m", "meso_luciani.studies", "repose", "--help"],
                            env=env, capture_output=True, text=True, check=True).stdout
    assert "--from-csv" in helped and "--dims" in helped and "--seeds" in helped
    # described by the study's module docstring (not its Study class's)
    assert " ".join(studies.module("repose").__doc__.split()[:8]) in " ".join(helped.split())


def test_the_shared_options_are_the_runners():
    parsed = arguments("A study.", missing=True, seeds=5).parse_args(["--missing", "--seeds", "2"])
    assert parsed.missing and parsed.seeds == 2 and parsed.jobs == 2 and not parsed.from_csv
    assert not hasattr(arguments("A study.").parse_args([]), "seeds")


class Squares(Study):
    """A study whose jobs are numbers and whose rows are their squares, kept in memory."""
    name, missing = "squares", True

    def __init__(self, committed):
        self.committed, self.written, self.ran, self.drawn = list(committed), [], [], []

    def jobs(self, args, done):
        return [n for n in range(4) if n * n not in done]

    def run(self, n):
        self.ran.append(n)
        return n * n

    def rows(self, results, done, args):
        return sorted(list(done) + list(results))

    def read(self):
        return list(self.committed)

    def write(self, rows):
        self.written.append(rows)

    def redraw(self, rows, args):
        self.write(rows)             # a redraw writes what it recomputed
        return rows

    def draw(self, rows):
        self.drawn.append(rows)

    def section(self, rows, elapsed):
        return [f"squares {rows} in {'the CSV' if elapsed is None else 'a run'}"]


def test_a_study_reads_runs_or_adds_to_its_committed_rows(capsys):
    """Study.main: --from-csv runs nothing and writes the redrawn rows; --missing runs only the
    jobs the committed rows lack, keeps those rows and gives no run time (the CSV's is the
    study's); a full run gives its own.  Each draws its rows and prints its section.  Fails if
    --from-csv ran anything or --missing lost the committed rows or ran them again."""
    study = Squares([0, 4])
    study.main(["--from-csv", "--gallery", ""])
    assert study.ran == [] and study.written == [[0, 4]] and study.drawn == [[0, 4]]
    assert "squares [0, 4] in the CSV" in capsys.readouterr().out
    study = Squares([0, 4])
    study.main(["--missing", "--jobs", "1", "--gallery", ""])
    assert study.ran == [1, 3] and study.written == [[0, 1, 4, 9]]
    assert "squares [0, 1, 4, 9] in the CSV" in capsys.readouterr().out
    study = Squares([0, 4])
    study.main(["--jobs", "2", "--gallery", ""])
    assert sorted(study.ran) == [0, 1, 2, 3] and study.written == [[0, 1, 4, 9]]
    assert "squares [0, 1, 4, 9] in a run" in capsys.readouterr().out


def test_a_study_puts_its_section_in_the_page_between_its_markers(tmp_path):
    """The section goes into --gallery's page in place of the study's old one, the rest of
    the page as it was."""
    from meso_luciani.docs import section

    class Marked(Squares):
        def section(self, rows, elapsed):
            return section("squares", "a test", [f"rows {rows}"])
    page = tmp_path / "gallery.md"
    page.write_text("# Gallery\n\n<!-- squares: written by a test -->\nold\n<!-- /squares -->\n"
                    "\n## Where this differs from the paper\n")
    Marked([0, 1, 4, 9]).main(["--from-csv", "--gallery", str(page)])
    text = page.read_text()
    assert "rows [0, 1, 4, 9]" in text and "old" not in text
    assert text.startswith("# Gallery") and text.endswith("## Where this differs from the paper\n")


def test_a_csv_study_runs_the_points_and_seeds_its_csv_lacks():
    """CsvStudy.jobs: every point over the first --seeds seeds, in order, less the (point,
    seed) of a committed row (read back as floats, the seed too).  Fails if a done run were run
    again, a missing one skipped, or --seeds ignored."""
    from meso_luciani.studies.runner import CsvStudy

    class Grid(CsvStudy):
        keys, seed_values = ("style", "x"), (11, 12, 13)

        def points(self):
            return [("a", 1.0), ("b", 2.0)]

    study = Grid()
    done = [{"style": "a", "x": 1.0, "seed": 12.0}]
    assert study.seeds == 3
    assert study.jobs(study.parse(["--seeds", "2"]), done) == [("a", 1.0, 11), ("b", 2.0, 11),
                                                               ("b", 2.0, 12)]
    assert len(study.jobs(study.parse([]), [])) == 6
