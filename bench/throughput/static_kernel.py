#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The pair kernels alone: LAMMPS's bench/in.lj melt with atoms that do not move (no fix), so
every style sees the same neighbour lists; best of N interleaved runs of the Pair time.

Run:  /usr/bin/python3 bench/throughput/static_kernel.py [N]
"""

import importlib.util
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("throughput", os.path.join(here, "run.py"))
throughput = importlib.util.module_from_spec(spec)
spec.loader.exec_module(throughput)

STYLES = {
    "lj/cut/opt 2.5": "pair_style lj/cut/opt 2.5\npair_coeff 1 1 1.0 1.0 2.5",
    "lj/cut 2.5": "pair_style lj/cut 2.5\npair_coeff 1 1 1.0 1.0 2.5",
    "meso IP1 (elastic-only kernel)": "pair_style meso/visco-elastic dtcheck no\npair_coeff 1 1 1.0 2.5 0 0",
    "meso IP1, kernel general": "pair_style meso/visco-elastic dtcheck no kernel general\n"
                                "pair_coeff 1 1 1.0 2.5 0 0",
}


def main(repeats):
    best = {}
    for _ in range(repeats):
        for name, pair in STYLES.items():
            result = throughput.run(throughput.melt(pair).replace("fix 1 all nve\n", ""))
            best[name] = min(best.get(name, float("inf")), result["pair"])
    reference = best["lj/cut/opt 2.5"]
    print("| pair style | Pair time (s) | x lj/cut/opt |\n|---|---|---|")
    for name, t in best.items():
        print(f"| {name} | {t:.3f} | {t / reference:.2f} |")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
