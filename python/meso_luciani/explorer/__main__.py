# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""python3 -m meso_luciani.explorer [--port N] [--scene NAME] [--particles N] [--workdir DIR]
[--time-scale T] [--run-unwatched] [--heartbeat S] [--header-timeout S] [--page-rate R]"""

import argparse
import asyncio
import signal
import sys

from .scenes import SCENES
from .server import HEADER_TIMEOUT, HEARTBEAT, PAGE_RATE, serve


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m meso_luciani.explorer",
                                     description="live MESO-LUCIANI parameter explorer "
                                                 "(binds to 127.0.0.1 only)")
    parser.add_argument("--port", type=int, default=0, help="port (default: any free one)")
    parser.add_argument("--scene", default="granular-column", choices=sorted(SCENES))
    parser.add_argument("--particles", type=int, default=None,
                        help="size the granular column to about this many particles")
    parser.add_argument("--workdir", default=None,
                        help="where worker logs and recordings go (default: ./explorer-output)")
    parser.add_argument("--time-scale", type=float, default=10.0,
                        help="at most this much simulated time per second (0: no limit)")
    parser.add_argument("--run-unwatched", action="store_true",
                        help="keep simulating while no page is connected (by default the "
                             "worker waits, using no CPU, until a page connects)")
    parser.add_argument("--heartbeat", type=float, default=HEARTBEAT,
                        help="seconds: a page that answers no ping or takes no frame for this "
                             f"long is dropped (default {HEARTBEAT:g})")
    parser.add_argument("--header-timeout", type=float, default=HEADER_TIMEOUT,
                        help="seconds a connection has to send its first request (default "
                             f"{HEADER_TIMEOUT:g})")
    parser.add_argument("--page-rate", type=float, default=PAGE_RATE,
                        help="messages a second one page may send, in bursts of twice as many "
                             f"(default {PAGE_RATE:g}); more are told to slow down")
    args = parser.parse_args(argv)
    if not (args.heartbeat > 0 and args.header_timeout > 0):
        parser.error("--heartbeat and --header-timeout must be > 0")
    if not 0.5 <= args.page_rate <= 1000:
        parser.error("--page-rate must be 0.5-1000 messages a second")
    if not 0 <= args.port <= 65535:
        parser.error("--port must be 0-65535")

    def ready(url):
        print(f"meso_luciani explorer: {url}  (Ctrl-C stops it)", flush=True)

    # `kill`, a service manager or a test stops it with SIGTERM: the same clean stop as Ctrl-C
    # (the worker ended, the port closed), not an exit that leaves the worker behind.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        asyncio.run(serve(args.port, args.scene, args.particles, args.workdir, ready,
                          max(0.0, args.time_scale), args.run_unwatched, args.heartbeat,
                          args.header_timeout, args.page_rate))
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
