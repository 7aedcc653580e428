"""rotbeam elastodyn: an ElastoDyn file for a blade and for a tower (target < 0.2 s each).

Run: python benchmarks/bench_elastodyn.py [--repeat 5]

* Blade: the NREL 5MW ElastoDyn main file (its blade file the template, BldNodes 17) at
  12.1 rpm: modes, pick, fits, ElastoDyn's sums, the file written.
* Tower: the NREL 5MW tower (the stations of its ElastoDyn tower file, 87.6 m, the
  tower-top mass of the deck's rotor and nacelle) as a TOML description, with the
  tower file as template.

Each is timed in-process (the command through click, imports done: the target) and as
a whole process (``python -m rotbeam elastodyn``, interpreter start-up and imports
included). Baselines measured in the same run: the finite-element solve alone, and
pyBmodes' own mode-shape workflow on the same deck (``pybmodes patch --dry-run``:
blade and tower together), in-process and as a process.
"""

from __future__ import annotations

import os

# The matrices are small (a few hundred dofs): BLAS threads only add contention.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

from _timing import median_time  # noqa: E402
from click.testing import CliRunner  # noqa: E402

from rotbeam.blade import load_blade  # noqa: E402
from rotbeam.blade.elastodyn_files import main_file_entries  # noqa: E402
from rotbeam.cli import cli  # noqa: E402
from rotbeam.modes.elastodyn_modes import elastodyn_practice  # noqa: E402
from rotbeam.modes.rotating import BladeSolver  # noqa: E402

DECK = (
    Path(__import__("pybmodes").__file__).parent
    / "_examples/reference_decks/nrel5mw_land/NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"
)


def tower_toml(folder: Path) -> tuple[Path, Path]:
    """The deck's tower as a TOML description, and its ElastoDyn tower file."""
    from openfast_io.FAST_reader import InputReader_OpenFAST

    reader = InputReader_OpenFAST()
    reader.read_ElastoDyn(str(DECK))
    ed = reader.fst_vt["ElastoDyn"]
    tower_file = Path(main_file_entries(DECK)["TwrFile"])
    reader.read_ElastoDynTower(str(tower_file))
    tw = reader.fst_vt["ElastoDynTower"]
    blade = load_blade(DECK, warn=False)
    top = ed["HubMass"] + ed["NacMass"] + ed["YawBrMass"] + ed["NumBl"] * blade.mass
    rows = {k: [float(x) for x in tw[k]] for k in ("HtFract", "TMassDen", "TwFAStif", "TwSSStif")}
    text = (
        f'[blade]\nname = "NREL 5MW tower"\nlength = {ed["TowerHt"] - ed["TowerBsHt"]!r}\n'
        f"[tip]\nmass = {top!r}\n[stations]\n"
        f"span = {rows['HtFract']}\nmass_per_length = {rows['TMassDen']}\n"
        f"flap_stiffness = {rows['TwFAStif']}\nedge_stiffness = {rows['TwSSStif']}\n"
        f"twist = {[0.0] * len(rows['HtFract'])}\n"
    )
    path = folder / "tower.toml"
    path.write_text(text, encoding="utf-8")
    return path, tower_file


def process_time(args: list[str], repeat: int) -> float:
    def run() -> None:
        subprocess.run(args, check=True, capture_output=True, timeout=300)

    return median_time(run, repeat)[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_elastodyn_") as tmp:
        measure(Path(tmp), args.repeat)


def measure(folder: Path, repeat: int) -> None:
    """Time the blade and tower commands and the baselines; print the table."""
    toml, tower_file = tower_toml(folder)
    runs = {
        "blade": [str(DECK), "--out", str(folder / "blade.dat"), "--force"],
        "tower": [str(toml), "--template", str(tower_file), "--out", str(folder / "tower.dat"),
                  "--force"],
    }  # fmt: skip
    runner = CliRunner()
    inproc, whole = {}, {}
    for name, cmd in runs.items():
        first = runner.invoke(cli, ["elastodyn", *cmd])  # warm-up: imports, caches
        assert first.exit_code == 0, first.output
        argv = ["elastodyn", *cmd]
        inproc[name] = median_time(lambda argv=argv: runner.invoke(cli, argv), repeat)[0]
        whole[name] = process_time([sys.executable, "-m", "rotbeam", *argv], repeat)

    blade = elastodyn_practice(load_blade(DECK, warn=False))[0]
    t_fe, _ = median_time(lambda: BladeSolver(blade).modes(12.1, 12), repeat)

    from pybmodes.workflows import run_patch

    def pyb() -> None:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            run_patch(DECK, dry_run=True)

    pyb()  # warm-up
    t_pyb, _ = median_time(pyb, repeat)
    entry = "import sys; from pybmodes.cli import main; sys.exit(main())"  # the console script
    pyb_cmd = [sys.executable, "-c", entry, "patch", str(DECK), "--dry-run"]
    t_pyb_proc = process_time(pyb_cmd, repeat)
    t_start = process_time([sys.executable, "-c", "import rotbeam.cli.elastodyn"], repeat)

    print(f"rotbeam elastodyn, NREL 5MW deck (median of {repeat})")
    for name in runs:
        verdict = "met" if inproc[name] < 0.2 else "MISSED"
        print(f"  {name}: in-process {inproc[name] * 1e3:7.1f} ms (target < 200 ms: {verdict}), "
              f"whole process {whole[name]:5.2f} s")  # fmt: skip
    both = inproc["blade"] + inproc["tower"]
    print(f"  baseline: blade finite-element solve alone (12 modes) {t_fe * 1e3:7.1f} ms  "
          f"(command / solve = {inproc['blade'] / t_fe:.1f})")  # fmt: skip
    print(f"  baseline: pybmodes patch --dry-run, blade + tower: in-process {t_pyb * 1e3:7.1f} ms "
          f"(pybmodes / rotbeam blade + tower = {t_pyb / both:.1f}), "
          f"whole process {t_pyb_proc:5.2f} s")  # fmt: skip
    print(f"  baseline: start-up (python -c 'import rotbeam.cli.elastodyn') {t_start:5.2f} s")


if __name__ == "__main__":
    main()
