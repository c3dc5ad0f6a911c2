# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""What a LAMMPS maintainer checks before taking a package into the tree: the licence and the
file headers, the package folder (README, headers that include only what their class needs,
no plugin entry point inside), rst cross-references and Restrictions, and a log file for every
example input."""

import hashlib
import pathlib
import re
import subprocess

import pytest

from conftest import ROOT, version_independent

pytestmark = version_independent

PACKAGE = ROOT / "src" / "MESO-LUCIANI"
SPDX = "SPDX-License-Identifier: GPL-2.0-only"
PROJECT_LINE = "MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)"


def tracked_files():
    listed = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if listed.returncode != 0:
        pytest.skip("not a git checkout")
    return [ROOT / name for name in listed.stdout.split()]


# What the repository's root may hold: the build, the docs' entry points and one folder per kind
# of thing (doc/testing.md says which change goes where).
ROOT_ENTRIES = {".ci", ".clang-format", ".gitignore", "CITATION.cff", "CMakeLists.txt", "CONTRIBUTING.md",
                "LICENSE", "Makefile", "README.md", "bench", "cmake", "doc", "examples", "python",
                "src", "tools", "unittest"}


def test_the_root_holds_only_its_allowlist():
    """Every tracked path's first component is on ROOT_ENTRIES: a stray log committed at the
    root (the 29Sep2021 `stdout` once was) fails it."""
    stray = sorted({path.relative_to(ROOT).parts[0] for path in tracked_files()} - ROOT_ENTRIES)
    assert not stray, f"not expected at the repository root: {stray}"


def test_the_version_has_one_home():
    """meso_luciani.__version__ is the version: CITATION.cff states the same one (CMake reads
    it from the package: the configure test below).  A release that bumps one and not the
    other fails it."""
    import meso_luciani
    cff = (ROOT / "CITATION.cff").read_text()
    assert re.search(r"^version: (\S+)$", cff, re.M).group(1) == meso_luciani.__version__
    assert re.fullmatch(r"\d+\.\d+\.\d+", meso_luciani.__version__)


def test_make_format_changes_nothing():
    """Every file `make format` names (its FORMATTED list, read from the Makefile) is as
    clang-format leaves it with .clang-format, LAMMPS's own settings: an edit that breaks the
    format, or a .clang-format that drifts from what the sources follow, fails it."""
    makefile = (ROOT / "Makefile").read_text().replace("\\\n", " ")
    patterns = re.search(r"^FORMATTED = (.*)$", makefile, re.M).group(1).split()
    files = sorted(str(f) for pattern in patterns for f in ROOT.glob(pattern))
    assert len(files) > 20
    checked = subprocess.run(["clang-format", "--dry-run", "--Werror", *files], cwd=ROOT,
                             capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr[-3000:]


FIRST_COMMIT_UNDER_THE_SUBJECT_RULE = "efc9af3"


def test_commit_messages_have_a_short_subject_then_a_blank_line():
    """From the commit where the rule began: every subject is at most 72 characters and is
    followed by a blank line, so `git log --oneline` reads (a long first line fails it)."""
    listed = subprocess.run(["git", "log", "--format=%H%x00%B%x01",
                             f"{FIRST_COMMIT_UNDER_THE_SUBJECT_RULE}^..HEAD"], cwd=ROOT,
                            capture_output=True, text=True)
    if listed.returncode != 0:
        pytest.skip("no git history back to the rule (a shallow clone or an export)")
    bad = []
    for entry in filter(str.strip, listed.stdout.split("\x01")):
        sha, message = entry.strip("\n").split("\x00")
        lines = message.split("\n")
        if len(lines[0]) > 72 or (len(lines) > 1 and lines[1].strip()):
            bad.append((sha[:7], lines[0]))
    assert not bad


def test_no_picture_is_stored_twice():
    """No two tracked PNGs have the same bytes: the gallery links to a scene's own picture
    rather than keeping a copy (a copy put back into doc/figures/gallery fails it)."""
    seen = {}
    for path in tracked_files():
        if path.suffix == ".png":
            seen.setdefault(hashlib.sha256(path.read_bytes()).hexdigest(), []).append(
                path.relative_to(ROOT).as_posix())
    assert not [paths for paths in seen.values() if len(paths) > 1]


def test_every_picture_a_page_shows_is_in_the_repository():
    """Every `![...](path)` in a tracked Markdown page names a tracked file, relative to the
    page (a gallery link left pointing at a removed copy fails it)."""
    tracked = set(tracked_files())
    missing = []
    for page in tracked:
        if page.suffix != ".md" or "node_modules" in page.parts:
            continue
        for link in re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", page.read_text()):
            if "://" not in link and (page.parent / link).resolve() not in tracked:
                missing.append((page.relative_to(ROOT).as_posix(), link))
    assert not missing


def is_source(path):
    return (path.suffix in (".cpp", ".h", ".py", ".sh", ".cmake", ".mjs", ".js", ".css", ".html")
            or path.name in ("CMakeLists.txt", "Makefile", "Install.sh")
            or path.name.startswith("in.") or path.relative_to(ROOT).as_posix() == ".ci/run")


def test_licence_is_gpl2_as_lammps():
    text = (ROOT / "LICENSE").read_text()
    assert "GNU GENERAL PUBLIC LICENSE" in text and "Version 2, June 1991" in text


def test_every_source_file_has_the_spdx_header():
    sources = [p for p in tracked_files() if p.exists() and is_source(p)]
    assert len(sources) > 50
    missing = [str(p.relative_to(ROOT)) for p in sources
               if not (SPDX in p.read_text()[:400] and PROJECT_LINE in p.read_text()[:400])]
    assert not missing, missing
    # LAMMPS's own Sandia copyright block belongs only to code LAMMPS has accepted
    this_file = pathlib.Path(__file__).resolve()
    sandia = [str(p.relative_to(ROOT)) for p in sources
              if p.resolve() != this_file and "Sandia Corporation" in p.read_text()]
    assert not sandia, sandia


def local_includes(path):
    return re.findall(r'^\s*#\s*include\s+[<"]([^>"]+)[>"]', path.read_text(), re.M)


def included_closure(header):
    """Every file a package header brings in through the package's own headers, and the
    standard or LAMMPS headers named on the way."""
    seen, todo = set(), [header.name]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        if (PACKAGE / name).exists():
            todo.extend(local_includes(PACKAGE / name))
    return seen - {header.name}


STYLE_HEADERS = sorted(h for h in PACKAGE.glob("*.h")
                       if re.search(r"^(Pair|Bond|Fix|Compute)Style\(", h.read_text(), re.M))


@pytest.mark.parametrize("header", STYLE_HEADERS, ids=[h.name for h in STYLE_HEADERS])
def test_style_headers_keep_the_law_out_of_lammps_style_tables(header):
    """LAMMPS's style_*.h include every style header in every file that creates styles: those
    headers must not bring meso_law.h (and its <functional>) with them."""
    closure = included_closure(header)
    assert "meso_law.h" not in closure and "functional" not in closure, closure


def test_there_is_one_style_header_per_style():
    assert {h.name for h in STYLE_HEADERS} == {
        "pair_meso_visco_elastic.h", "bond_meso_visco_elastic.h", "fix_meso_ground.h",
        "fix_meso_nve.h", "fix_meso_bond_state.h", "compute_meso_contacts.h"}


def test_the_plugin_entry_point_is_outside_the_package_folder():
    inside = [p.name for p in PACKAGE.iterdir()
              if p.suffix in (".cpp", ".h") and "lammpsplugin_init" in p.read_text()]
    assert not inside, inside
    assert "lammpsplugin_init" in (ROOT / "src" / "plugin" / "meso_luciani_plugin.cpp").read_text()


def test_the_package_readme_names_every_file():
    readme = (PACKAGE / "README").read_text()
    for path in PACKAGE.iterdir():
        if path.suffix in (".cpp", ".h"):
            assert path.stem in readme, path.name
    assert "29Sep2021" in readme and "29Aug2024" in readme and "C++11" in readme


def test_the_package_compiles_as_cpp11():
    cmake = (ROOT / "CMakeLists.txt").read_text()
    assert re.search(r"set\(CMAKE_CXX_STANDARD 11\)", cmake)
    assert re.search(r"set\(CMAKE_CXX_EXTENSIONS OFF\)", cmake)


DOC_PAGES = sorted((ROOT / "doc").glob("*.rst"))


@pytest.mark.parametrize("page", DOC_PAGES, ids=[p.name for p in DOC_PAGES])
def test_doc_links_point_at_rst_pages_and_restrictions_name_the_package(page):
    text = page.read_text()
    ours_md = {p.stem for p in (ROOT / "doc").glob("*.md")}
    targets = re.findall(r":doc:`[^`<]*<([^>]+)>`|:doc:`([^`<]+)`", text)
    for target in (a or b for a, b in targets):
        assert target not in ours_md, f"{page.name}: :doc: link to the markdown page {target}"
        if target.startswith(("pair_meso", "bond_meso", "fix_meso", "compute_meso")):
            assert (ROOT / "doc" / f"{target}.rst").exists(), target
    restrictions = text.split("Restrictions", 1)[1].split("Related commands", 1)[0]
    assert "part of the MESO-LUCIANI package" in restrictions, page.name


EXAMPLE_INPUTS = sorted(p for p in (ROOT / "examples").glob("*/in.*"))


def test_every_scene_is_registered_once_with_its_inputs_and_readme():
    """examples/ and meso_luciani.scenes agree: every folder is a registered scene with a
    README, every input script in it is one its entry lists (make-logs.sh and the gallery read
    the entry), and every module an entry names has its gallery section.  A new input or folder
    that is not registered, or an entry whose input was renamed, fails it."""
    from meso_luciani import scenes
    folders = {p.name for p in (ROOT / "examples").iterdir() if p.is_dir()}
    assert folders == set(scenes.REGISTRY), (sorted(folders - set(scenes.REGISTRY)),
                                             sorted(set(scenes.REGISTRY) - folders))
    assert sorted(scenes.inputs()) == EXAMPLE_INPUTS
    for name in scenes.REGISTRY:
        assert (ROOT / "examples" / name / "README.md").is_file(), name
        module = scenes.module(name)
        assert module is None or callable(module.gallery_section), name
        if scenes.get(name).short is not None:     # its main input has the short mode
            text = scenes.inputs(name)[0].read_text()
            assert "${short}" in text or re.search(r"^variable\s+short\s+index", text, re.M), name


@pytest.mark.parametrize("script", EXAMPLE_INPUTS,
                         ids=[str(p.relative_to(ROOT / "examples")) for p in EXAMPLE_INPUTS])
def test_every_example_input_checks_its_neighbour_list_every_step(script):
    """Every input, itself or through the scene it includes, sets `neigh_modify delay 0 every 1
    check yes`, 29Aug2024's default, so that both LAMMPS versions run the same scene: under
    Debian 29Sep2021's delay 10 the channel's wake heated from T 0.2 to 30, and the
    Kelvin-Helmholtz scene had 394 dangerous builds in 399.  An input that leaves it to the
    version's default fails."""
    def sets_it(path):
        text = path.read_text()
        if re.search(r"^neigh_modify\s.*\bdelay 0 every 1 check yes", text, re.M):
            return True
        included = re.findall(r"^include\s+\$\{scenes\}/(\S+)", text, re.M)
        return any(sets_it(ROOT / "examples" / name) for name in included)
    assert sets_it(script), script.name


@pytest.mark.parametrize("script", EXAMPLE_INPUTS,
                         ids=[str(p.relative_to(ROOT / "examples")) for p in EXAMPLE_INPUTS])
def test_every_example_input_has_a_log_of_the_version_it_names(script):
    name = script.name[len("in."):]
    logs = sorted(script.parent.glob(f"log.*.{name}.g++.*"))
    assert logs, f"no log.<date>.{name}.g++.<procs> beside {script.name} (examples/make-logs.sh)"
    months = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
    for log in logs:
        date, procs = re.match(rf"log\.(\w+)\.{re.escape(name)}\.g\+\+\.(\d+)$", log.name).groups()
        day, month, year = re.match(r"(\d+)([A-Z][a-z]{2})(\d{4})$", date).groups()
        assert month in months
        first = log.read_text().splitlines()[0]
        assert first.startswith(f"LAMMPS ({int(day)} {month} {year}"), (log.name, first)
        text = log.read_text()
        assert "Total wall time" in text and "ERROR" not in text, log.name
        assert f"on {procs} procs" in text, log.name


@pytest.mark.parametrize("version,accepted", [("8 Apr 2021", False), ("29 Sep 2021", True),
                                              ("29 Aug 2024", True), ("22 Jul 2025", True)])
def test_cmake_reads_the_version_and_rejects_lammps_older_than_29Sep2021(tmp_path, version,
                                                                         accepted):
    """A tree with only the two files the configuration reads before it looks for MPI."""
    src = tmp_path / "lammps" / "src"
    src.mkdir(parents=True)
    (src / "version.h").write_text(f'#define LAMMPS_VERSION "{version}"\n')
    (src / "lammpsplugin.h").write_text("")
    result = subprocess.run(["cmake", "-S", str(ROOT), "-B", str(tmp_path / "build"),
                             f"-DLAMMPS_SOURCE_DIR={src}", f"-DLAMMPS_LIBRARY={src / 'version.h'}",
                             "-DBUILD_TESTING=OFF"], capture_output=True, text=True, timeout=300)
    output = result.stdout + result.stderr
    if accepted:
        day, month, year = version.split()
        number = f"{year}{'JanFebMarAprMayJunJulAugSepOctNovDec'.index(month) // 3 + 1:02d}{int(day):02d}"
        assert f"MESO-LUCIANI: LAMMPS {number}," in output, output[-2000:]
        import meso_luciani   # the project's version, read from the Python package
        assert f"MESO-LUCIANI {meso_luciani.__version__}\n" in output, output[-2000:]
        # a LAMMPS newer than the newest tested one is named in a warning with the tested ones
        newer = int(number) > 20240829
        # CMake wraps a warning's lines where its text (the tree's path too) makes them long
        flat = " ".join(output.split())
        assert ("is newer than the versions this package is tested with" in flat) == newer
        assert not newer or "29Sep2021" in flat.split("is newer than")[1][:200]
    else:
        assert result.returncode != 0
        flat = " ".join(output.split())
        assert "too old: the package needs LAMMPS 29Sep2021 or newer" in flat, output[-2000:]
        assert "29Aug2024" in output


def fake_release(folder, name, top, version):
    """A tarball `name` in `folder` whose one top folder `top` holds only src/version.h."""
    import tarfile
    src = folder / "tree" / top / "src"
    src.mkdir(parents=True)
    (src / "version.h").write_text(f'#define LAMMPS_VERSION "{version}"\n')
    with tarfile.open(folder / name, "w:gz") as tar:
        tar.add(folder / "tree" / top, arcname=top)
    return folder / name


def unpack_2024(tmp_path, **env):
    """cmake/lammps-29Aug2024.sh from a copy of the checkout's cmake/ with no ../shared beside
    it (a clone anywhere but this project's machines), its cache in tmp_path."""
    import os
    import shutil
    repo = tmp_path / "clone"
    shutil.copytree(ROOT / "cmake", repo / "cmake", dirs_exist_ok=True)
    environment = {k: v for k, v in os.environ.items() if not k.startswith("MESO_LAMMPS_")}
    environment.update(MESO_CACHE=str(tmp_path / "cache"), **env)
    return subprocess.run(["bash", str(repo / "cmake" / "lammps-29Aug2024.sh")], env=environment,
                          capture_output=True, text=True, timeout=120)


def test_the_2024_source_is_fetched_checked_and_cached_without_shared(tmp_path):
    """With no tarball beside the clone, the release comes from MESO_LAMMPS_URL (a file:// URL
    stands in for upstream's archive, whose top folder is lammps-stable_29Aug2024/), is checked
    for "29 Aug 2024" and cached: a second run with the URL gone fetches nothing.  A release of
    another version is refused, and a URL that cannot be fetched stops with a message naming
    both ways out.  Fails if the script still needed ../shared, or took any tarball."""
    good = fake_release(tmp_path / "good", "stable_29Aug2024.tar.gz", "lammps-stable_29Aug2024",
                        "29 Aug 2024")
    result = unpack_2024(tmp_path, MESO_LAMMPS_URL=good.as_uri())
    assert result.returncode == 0, result.stderr
    src = tmp_path / "cache" / "lammps-29Aug2024" / "src"
    assert result.stdout.strip().splitlines()[-1] == str(src) and (src / "version.h").exists()
    assert "fetching file://" in result.stderr
    again = unpack_2024(tmp_path, MESO_LAMMPS_URL=(tmp_path / "gone.tar.gz").as_uri())
    assert again.returncode == 0 and "fetching" not in again.stderr, again.stderr
    wrong = fake_release(tmp_path / "wrong", "stable_2Aug2023.tar.gz", "lammps-stable_2Aug2023",
                         "2 Aug 2023")
    refused = unpack_2024(tmp_path / "other", MESO_LAMMPS_URL=wrong.as_uri())
    assert refused.returncode == 1 and "is not LAMMPS 29 Aug 2024" in refused.stderr
    offline = unpack_2024(tmp_path / "offline", MESO_LAMMPS_URL=(tmp_path / "none").as_uri())
    assert offline.returncode == 1
    assert "MESO_LAMMPS_TARBALL" in offline.stderr and "MESO_LAMMPS_URL" in offline.stderr
    assert not (tmp_path / "offline" / "cache" / "downloads" / "none.part").exists()


@pytest.mark.parametrize("cache,message", [
    (None, "has no CMakeCache.txt"),
    ("installed", "is an installed LAMMPS: its include/lammps has only the headers"),
    ("BUILD_SHARED_LIBS:BOOL=OFF\nBUILD_MPI:BOOL=ON\n", "was built as a static library"),
    ("BUILD_SHARED_LIBS:BOOL=ON\nBUILD_MPI:BOOL=OFF\n", "was built without MPI")])
def test_a_lammps_build_folder_the_plugin_cannot_use_is_refused_when_configuring(tmp_path, cache,
                                                                                message):
    """-DLAMMPS_BUILD_DIR= a folder with no CMake cache, an installed LAMMPS (too few headers for
    a plugin), a static LAMMPS, or a serial one (its STUBS mpi.h against the system MPI the
    plugin links would be a silent ABI mismatch): the configuration stops, saying which and
    what to do.  Fails if a serial LAMMPS configured."""
    lammps_build = tmp_path / "lammps-build"
    lammps_build.mkdir()
    if cache == "installed":    # what cmake --install writes, and find_package(LAMMPS) finds
        config = lammps_build / "lib" / "cmake" / "LAMMPS"
        config.mkdir(parents=True)
        (config / "LAMMPSConfig.cmake").write_text("")
    elif cache is not None:
        (lammps_build / "CMakeCache.txt").write_text(
            f"lammps_SOURCE_DIR:STATIC={tmp_path / 'lammps' / 'cmake'}\n" + cache)
    result = subprocess.run(["cmake", "-S", str(ROOT), "-B", str(tmp_path / "build"),
                             f"-DLAMMPS_BUILD_DIR={lammps_build}", "-DBUILD_TESTING=OFF"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode != 0
    assert message in " ".join((result.stdout + result.stderr).split()), result.stderr[-2000:]
