# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Readers of LAMMPS's outputs: text dumps (per-atom and local) and the block files of
fix ave/chunk, fix ave/time and fix ave/correlate."""

import numpy as np


def read_dump(path):
    """{timestep: {column: numpy array}} from a LAMMPS 'dump custom' text file, rows sorted by
    atom ID when there is an id column."""
    frames, lines = {}, open(path).read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            columns = lines[k + 8].split()[2:]
            rows = np.array([[float(w) for w in line.split()] for line in lines[k + 9:k + 9 + n]])
            rows = rows.reshape(n, len(columns))
            if "id" in columns:
                rows = rows[np.argsort(rows[:, columns.index("id")])]
            frames[step] = {name: rows[:, c] for c, name in enumerate(columns)}
            k += 9 + n
        else:
            k += 1
    return frames


def read_local_frames(path):
    """Every frame of a 'dump local' text file: {timestep: 2d array, one row per entry}."""
    lines, frames, k = open(path).read().splitlines(), {}, 0
    step = None
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            k += 2
        elif lines[k].startswith("ITEM: NUMBER OF ENTRIES"):
            n = int(lines[k + 1])
            start = k + 2
            while not lines[start].startswith("ITEM: ENTRIES"):
                start += 1
            rows = [[float(w) for w in line.split()] for line in lines[start + 1:start + 1 + n]]
            frames[step] = np.array(rows).reshape(n, -1) if n else np.zeros((0, 0))
            k = start + 1 + n
        else:
            k += 1
    return frames


def read_local_dump(path):
    """The last frame of a 'dump local' text file, as a 2d array (one row per entry)."""
    frames = read_local_frames(path)
    return frames[max(frames)] if frames else None


def blocks(path, header_words):
    """[(timestep, rows)] of every block of a LAMMPS output of blocks: fix ave/chunk (a header
    line of 3 words: timestep, chunks, count), fix ave/time in vector mode or fix ave/correlate
    (2: timestep, rows), each header followed by its rows, which have more words."""
    lines = [l.split() for l in open(path) if l.strip() and not l.startswith("#")]
    starts = [k for k, words in enumerate(lines) if len(words) == header_words]
    return [(int(lines[k][0]), np.array([[float(w) for w in words]
                                         for words in lines[k + 1:end]]))
            for k, end in zip(starts, starts[1:] + [len(lines)])]


def last_block(path, header_words):
    """The rows of the last block of a LAMMPS output of blocks (see `blocks`)."""
    return blocks(path, header_words)[-1][1]


def read_chunk_profile(path):
    """The last block of a `fix ave/chunk` file of 1d bins with one value: (coordinate, count,
    value) arrays, one entry per bin."""
    rows = last_block(path, 3)
    return rows[:, 1], rows[:, 2], rows[:, 3]
