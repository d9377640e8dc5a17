#!/usr/bin/env python3
"""`planar plan` beside OMPL's own planar-chain benchmarks, in one run.

Usage: python3 benches/scripts/ompl_chain_compare.py [SEEDS] [options]

Needs the Debian package `libompl-dev` (OMPL 1.5.2 on bookworm; it brings
Boost and Eigen) and g++; builds benches/peers/ompl_chain.cpp into
target/ompl-peer/ (see that file for what is OMPL's and what differs). Build
`planar` first: `cargo build --release -p planar-cli`.

In one run, one after another on this machine:
- OMPL: KPIECE1, STRIDE and RRT-Connect (OMPL's defaults) on every OMPL
  problem of the table PAIRS below: the horn of KinematicChainBenchmark.cpp
  at 10, 15, 20, 25 and 30 links with the demo's checker (walls and
  self-intersection, `self`) and with its walls alone (`walls`), the
  corridor and constricted problems of demos/PlanarManipulator/; SEEDS runs
  each (one process per problem and planner, seeded 1, the runs one after
  another as OMPL's Benchmark does them), each within --ompl-timeout
  seconds. Per run: solve time and simplify time, as Benchmark records
  them.
- `target/release/planar plan SCENE --seed S` for S = 0..SEEDS on the
  matching scene of configs/scenes/ (the table's first file that exists;
  "not yet" when none does), its default budget (5 s): the wall time of the
  whole command, process start, loading and writing the plan included,
  nothing subtracted; success is exit 0 with `"status":"ok"`.
- The floor: `planar check configs/robots/planar-2r.toml`, a command that
  does no work, SEEDS times.
Problem by problem: OMPL's runs, then ours on the scenes that match.

Writes the tables into docs/benchmarks.md as the section "## OMPL's planar
chains" (kept by `cargo xtask bench`), replacing it if present, else before
"## Trajectories"; --print-only prints it instead. KPIECE1's simplified
paths go to target/ompl-peer/paths/PROBLEM-N-COLLISION-kpiece.csv (degrees,
one row per state, consecutive rows joined by straight joint-space motions)
for a later TOPP-RA timing (benches/scripts/toppra_compare.py has the
machinery).

Options: --ompl-timeout S (default 5), --planners kpiece,stride,rrtconnect,
--fine-resolution R (KPIECE1 again on the self-collision horns of 20-30
links at motion resolution R, default 0.001; 0: not),
--only SUBSTRING (rows whose OMPL problem or scene contains it), --skip-ompl
(the planar side alone, for a quick look), --print-only, --resume (reuse
the results of an interrupted run with the same SEEDS and --ompl-timeout,
kept in target/ompl-peer/results-SEEDS-TIMEOUT.json as each row is done).
Development runs: `python3 benches/scripts/ompl_chain_compare.py 3
--ompl-timeout 2 --print-only`.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
PLANAR = pathlib.Path(os.environ.get("PLANAR_BIN", ROOT / "target" / "release" / "planar"))
SOURCE = ROOT / "benches" / "peers" / "ompl_chain.cpp"
PEER_DIR = ROOT / "target" / "ompl-peer"
BINARY = PEER_DIR / "ompl_chain"
DOC = ROOT / "docs" / "benchmarks.md"
HEADING = "## OMPL's planar chains"
KEPT = "<!-- kept by cargo xtask bench: made by benches/scripts/ompl_chain_compare.py -->"
FLOOR = ["check", str(ROOT / "configs" / "robots" / "planar-2r.toml")]
PLANNERS = {"kpiece": "KPIECE1", "stride": "STRIDE", "rrtconnect": "RRT-Connect"}

# The comparison: (our scene files, the first that exists is used; the OMPL
# problem, links, collision). OMPL's horn joints always wrap, so the ±180
# and the continuous-joint scenes both meet the same OMPL problem. The
# walls-only horns and corridor-20 are OMPL's problems with the links in
# parallel planes (docs/formats.md); the rest are the self-collision scenes
# of issue 20 (item 4), "not yet" until they are in configs/scenes/.
PAIRS = (
    [((f"horn-{n}",), ("horn", n, "walls")) for n in (10, 15, 20, 25, 30)]
    + [((f"horn-{n}-self",), ("horn", n, "self")) for n in (10, 15, 20, 25, 30)]
    + [((f"horn-{n}-continuous", f"horn-{n}-self-continuous", f"horn-{n}-cont"),
        ("horn", n, "self")) for n in (20, 30)]
    + [(("corridor-20",), ("corridor", 20, "walls"))]
    + [((f"corridor-{n}-self",), ("corridor", n, "self")) for n in (10, 20)]
    + [((f"constricted-{n}-self",), ("constricted", n, "self")) for n in (10, 20)]
)

# Issue 20's targets: planar's median at most this fraction of KPIECE1's
# median solve + simplify, measured in the same run.
# KPIECE1 again at a finer motion resolution on these problems (OMPL's
# default, 1% of the extent, lets links pass through the walls and through
# each other between two checked states: the dense column).
FINE = {("horn", 20, "self"), ("horn", 25, "self"), ("horn", 30, "self")}

TARGETS = {("horn", 20, "self"): 1 / 3, ("horn", 25, "self"): 1 / 3, ("horn", 30, "self"): 1 / 3,
           ("horn", 25, "walls"): 1.0, ("horn", 30, "walls"): 1.0}


def build():
    if BINARY.exists() and BINARY.stat().st_mtime > SOURCE.stat().st_mtime:
        return
    PEER_DIR.mkdir(parents=True, exist_ok=True)
    include = pathlib.Path("/usr/include/ompl-1.5")
    if not include.exists():
        sys.exit("ompl_chain_compare: OMPL not found (apt-get install libompl-dev)")
    # Not -march=native: Eigen's alignment must match the system libompl's
    # build (a mismatch crashes in the projection code). Debian's ompl.pc
    # names libraries that do not exist (`-L_link_dirs-NOTFOUND`), hence
    # the flags by hand.
    subprocess.run(["g++", "-std=c++17", "-O2", f"-I{include}", "-I/usr/include/eigen3",
                    "-o", str(BINARY), str(SOURCE), "-lompl", "-lpthread"], check=True)


def ompl_version():
    try:
        out = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "libompl-dev"],
                             capture_output=True, text=True).stdout.strip()
        return out or "unknown"
    except OSError:
        return "unknown"


def run_ompl(problem, n, collision, planner, runs, timeout, resolution=None):
    """Per run: (status, solve s, simplify s, dense-valid or None, tree
    vertices, states checked while solving). A run
    that hangs (ompl_chain's watchdog ends the process) counts as a failure
    and the remaining runs go on in a new process, seeded 1 + runs done."""
    paths = None
    if planner == "kpiece" and resolution is None:
        (PEER_DIR / "paths").mkdir(parents=True, exist_ok=True)
        paths = PEER_DIR / "paths" / f"{problem}-{n}-{collision}-kpiece.csv"
    out = []
    while len(out) < runs:
        command = [str(BINARY), problem, str(n), collision, planner, str(runs - len(out)),
                   str(timeout), str(1 + len(out))]
        if paths:
            part = paths.with_suffix(f".part{len(out)}")
            command.append(str(part))
        env = dict(os.environ)
        if resolution is not None:
            env["OMPL_CHAIN_RESOLUTION"] = f"{resolution:g}"
        else:
            env.pop("OMPL_CHAIN_RESOLUTION", None)
        done = subprocess.run(command, capture_output=True, text=True, env=env,
                              timeout=(runs - len(out)) * (timeout + 30) + 60)
        if done.returncode not in (0, 3):
            sys.exit(f"ompl_chain_compare: {' '.join(command)} failed: {done.stderr.strip()}")
        first = len(out)
        for line in done.stdout.splitlines():
            word = line.split()
            if len(word) != 9 or word[0] != "run":
                sys.exit(f"ompl_chain_compare: unexpected ompl_chain output: {line!r}")
            dense = {"ok": True, "bad": False}.get(word[6])
            # The search's work: tree vertices and states checked.
            out.append((word[2], float(word[3]), float(word[4]), dense, int(word[7]), int(word[8])))
        if paths:
            # Runs renumbered from the whole row's count.
            rows = part.read_text().splitlines()
            part.unlink()
            with open(paths, "w" if first == 0 else "a") as f:
                if first == 0:
                    f.write(rows[0] + "\n")
                for row in rows[1:]:
                    run, rest = row.split(",", 1)
                    f.write(f"{int(run) + first},{rest}\n")
        if done.returncode == 3:
            print(f"ompl_chain_compare: {' '.join(command)}: a run hung", file=sys.stderr)
        elif len(out) < runs:
            sys.exit(f"ompl_chain_compare: {' '.join(command)} ended early")
    return out


def run_planar(args, out):
    """(ok, wall s) of one `planar ARGS`."""
    started = time.perf_counter()
    done = subprocess.run([str(PLANAR)] + args + ["--out", str(out)], capture_output=True,
                          timeout=120)
    elapsed = time.perf_counter() - started
    ok = False
    if done.returncode == 0 and args[0] == "plan":
        ok = json.loads(out.read_text()).get("status") == "ok"
    elif done.returncode == 0:
        ok = True
    return ok, elapsed


def ms_range(values):
    """'median (min–max)' in ms, or '-'."""
    if not values:
        return "-"
    ms = sorted(v * 1e3 for v in values)
    return f"{fmt(statistics.median(ms))} ({fmt(ms[0])}–{fmt(ms[-1])})"


def planner_label(planner, opts):
    if planner == "kpiece-fine":
        return f"KPIECE1, resolution {opts.fine_resolution:g}"
    return PLANNERS[planner]


def count_range(values):
    """'median (min–max)' of counts, or '-'."""
    if not values:
        return "-"
    v = sorted(values)
    return f"{statistics.median(v):,.0f} ({v[0]:,}–{v[-1]:,})"


def fmt(ms):
    if ms >= 100:
        return f"{ms:,.0f}"
    if ms >= 10:
        return f"{ms:.1f}"
    return f"{ms:.2f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("seeds", nargs="?", type=int, default=20)
    parser.add_argument("--ompl-timeout", type=float, default=5.0)
    parser.add_argument("--planners", default="kpiece,stride,rrtconnect")
    parser.add_argument("--only", default="")
    parser.add_argument("--skip-ompl", action="store_true")
    parser.add_argument("--print-only", action="store_true")
    parser.add_argument("--resume", action="store_true")
    parser.add_argument("--fine-resolution", type=float, default=0.001,
                        help="KPIECE1's motion resolution in the extra rows (0: no extra rows)")
    opts = parser.parse_args()
    planners = [p for p in opts.planners.split(",") if p]
    for p in planners:
        if p not in PLANNERS:
            sys.exit(f"ompl_chain_compare: unknown planner `{p}` ({', '.join(PLANNERS)})")
    if not PLANAR.exists():
        sys.exit(f"ompl_chain_compare: {PLANAR} missing (cargo build --release -p planar-cli)")
    if not opts.skip_ompl:
        build()

    scenes_dir = ROOT / "configs" / "scenes"
    pairs = []
    for names, key in PAIRS:
        scene = next((scenes_dir / f"{s}.toml" for s in names if (scenes_dir / f"{s}.toml").exists()),
                     None)
        label = scene.stem if scene else names[0]
        if opts.only and opts.only not in label and opts.only not in f"{key[0]}-{key[1]}-{key[2]}":
            continue
        pairs.append((label, scene, key))
    problems = list(dict.fromkeys(key for _, _, key in pairs))

    # Problem by problem, OMPL's runs then ours, so that the two sides of a
    # row are measured close together on a machine whose load may change.
    ompl = {}
    planar = {}
    cache_file = PEER_DIR / f"results-{opts.seeds}-{opts.ompl_timeout:g}.json"
    cache = {}
    if opts.resume and cache_file.exists():
        cache = json.loads(cache_file.read_text())

    def cached(name, compute):
        if name not in cache:
            cache[name] = compute()
            cache.setdefault("load", []).append(os.getloadavg()[0])
            PEER_DIR.mkdir(parents=True, exist_ok=True)
            cache_file.write_text(json.dumps(cache))
        return cache[name]

    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "out"
        floor = cached("floor", lambda: [run_planar(FLOOR, out)[1] for _ in range(opts.seeds)])
        for key in problems:
            for planner in [] if opts.skip_ompl else planners:
                runs = cached(f"ompl {key} {planner}",
                              lambda: run_ompl(*key, planner, opts.seeds, opts.ompl_timeout))
                ompl[key + (planner,)] = runs
                solved = [r for r in runs if r[0] == "exact"]
                print(f"ompl {key} {planner}: {len(solved)}/{len(runs)} solved, solve "
                      f"{ms_range([r[1] for r in solved])} ms", file=sys.stderr, flush=True)
                if planner == "kpiece" and key in FINE and opts.fine_resolution > 0:
                    r = opts.fine_resolution
                    ompl[key + ("kpiece-fine",)] = cached(
                        f"ompl {key} kpiece resolution {r:g}",
                        lambda: run_ompl(*key, planner, opts.seeds, opts.ompl_timeout, r))
            for label, scene, pair_key in pairs:
                if pair_key != key or scene is None or label in planar:
                    continue
                planar[label] = cached(f"planar {label}", lambda: [
                    run_planar(["plan", str(scene), "--seed", str(s)], out)
                    for s in range(opts.seeds)])
                ok = [t for good, t in planar[label] if good]
                print(f"planar {label}: {len(ok)}/{opts.seeds}, {ms_range(ok)} ms",
                      file=sys.stderr, flush=True)

    section = report(opts, planners, problems, pairs, ompl, planar, floor, cache.get("load"))
    if opts.print_only:
        print(section)
    else:
        write_section(section)
        print(section)


def report(opts, planners, problems, pairs, ompl, planar, floor, load):
    k = opts.seeds
    lines = [HEADING, KEPT, ""]
    lines.append(
        f"OMPL's own planar-chain benchmarks (OMPL {ompl_version()}, Debian's `libompl-dev`) "
        "beside `planar plan` on the matching scenes, in one run of `python3 "
        f"benches/scripts/ompl_chain_compare.py {k}"
        + (f" --ompl-timeout {opts.ompl_timeout:g}" if opts.ompl_timeout != 5.0 else "")
        + f"` (this machine, {os.cpu_count()} cores, nothing pinned"
        + (f"; the 1-minute load average {min(load):.1f}–{max(load):.1f} as the rows ended"
           if load else "")
        + "). The OMPL side "
        "is `benches/peers/ompl_chain.cpp`: the horn of `demos/KinematicChainBenchmark.cpp` "
        "(`createHornEnvironment(N, ln N / N)`, wrapping joints, the demo's segment checker "
        "with the chain's self-intersection (`self`) or without it (`walls`), OMPL's default "
        "motion resolution, the demo's `KinematicChainProjector`), and the corridor and "
        "constricted problems of `demos/PlanarManipulator/` (their checker, FABRIK goal "
        "sampling, resolution 0.001), transcribed from OMPL 1.5.2's sources; the planners "
        "with OMPL's defaults. "
        f"{k} runs per row within {opts.ompl_timeout:g} s each; solve is "
        "`SimpleSetup::solve`, simplify `simplifySolution()` (what OMPL's Benchmark records "
        "as time and simplification time), medians and ranges over the exactly solved "
        "runs. \"Dense\" counts the simplified paths whose every motion is still valid "
        "for OMPL's own checker at 100 times its motion resolution (OMPL certifies states "
        "a step apart, not the motion between them). Tree vertices and states checked: the "
        "planner's data after the solve and its validity checks while solving (goal "
        "sampling included), the size of the search. \"Hung\": runs whose solve was still "
        "running 10 s past its budget, not checking its termination condition any more "
        "(RRT-Connect on the self-collision horns: a nearest-neighbour query on a state of "
        "garbage values); they count as failures, and the row's remaining runs go on in a new "
        "process.")
    lines.append("")
    if ompl:
        lines.append("| problem | links | collision | planner | solved | solve ms | simplify ms | "
                     "solve + simplify ms | dense | tree vertices | states checked |")
        lines.append("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|")
        for key in problems:
            for planner in planners + ["kpiece-fine"]:
                runs = ompl.get(key + (planner,))
                if runs is None:
                    continue
                solved = [r for r in runs if r[0] == "exact"]
                dense = sum(1 for r in solved if r[3])
                hung = sum(1 for r in runs if r[0] == "hung")
                lines.append(
                    f"| {key[0]} | {key[1]} | {key[2]} | {planner_label(planner, opts)} | "
                    f"{len(solved)}/{len(runs)}{f' ({hung} hung)' if hung else ''} | "
                    f"{ms_range([r[1] for r in solved])} | "
                    f"{ms_range([r[2] for r in solved])} | "
                    f"{ms_range([r[1] + r[2] for r in solved])} | "
                    f"{f'{dense}/{len(solved)}' if solved else '-'} | "
                    f"{count_range([r[4] for r in solved if len(r) > 5])} | "
                    f"{count_range([r[5] for r in solved if len(r) > 5])} |")
        lines.append("")
    lines.append(
        f"`planar plan SCENE --seed S`, S = 0..{k}, its default budget (5 s), the wall time of "
        "the whole command (process start, loading, planning, certifying, timing and "
        "writing the plan), nothing subtracted; a command that does no work (`planar check "
        f"configs/robots/planar-2r.toml`) takes {ms_range(floor)} ms. The ratio is our "
        "median over KPIECE1's median solve + simplify; the target is issue 20's.")
    lines.append("")
    if opts.fine_resolution > 0:
        lines.append(
            f"The last column: our median over KPIECE1's at motion resolution "
            f"{opts.fine_resolution:g} ({opts.fine_resolution / 0.01:g} of OMPL's default "
            "step, 0.01 of the extent), where its search can no longer step through walls "
            "and links as easily (its dense column in the table above).")
        lines.append("")
    lines.append("| scene | OMPL problem | `planar plan` solved | `planar plan` ms | "
                 "KPIECE1 solve + simplify ms | ratio | target | ratio to KPIECE1 at the "
                 "finer resolution |")
    lines.append("|---|---|---:|---:|---:|---:|---:|---:|")
    for label, scene, key in pairs:
        problem = f"{key[0]}-{key[1]} {key[2]}"
        runs = ompl.get(key + ("kpiece",))
        solved = [r[1] + r[2] for r in runs if r[0] == "exact"] if runs else []
        theirs = statistics.median(solved) if solved else None
        target = TARGETS.get(key)
        target_text = "-" if target is None else ("≤ 1/3" if target < 1 else "≤ 1")
        fine_runs = ompl.get(key + ("kpiece-fine",))
        fine = [r[1] + r[2] for r in fine_runs if r[0] == "exact"] if fine_runs else []
        if scene is None:
            lines.append(f"| {label} | {problem} | not yet | - | "
                         f"{ms_range(solved) if runs else '-'} | - | {target_text} | - |")
            continue
        ours = [t for good, t in planar[label] if good]
        ratio = "-"
        if ours and theirs:
            ratio = f"{statistics.median(ours) / theirs:.2f}"
            if target is not None:
                ratio += " ✓" if statistics.median(ours) / theirs <= target else " ✗"
        fine_ratio = "-"
        if ours and fine:
            fine_ratio = f"{statistics.median(ours) / statistics.median(fine):.2f}"
        lines.append(f"| {label} | {problem} | {len(ours)}/{len(planar[label])} | {ms_range(ours)} | "
                     f"{ms_range(solved) if runs else '-'} | {ratio} | {target_text} | "
                     f"{fine_ratio} |")
    lines.append("")
    lines.append(
        "KPIECE1's simplified paths are in `target/ompl-peer/paths/` "
        "(`PROBLEM-N-COLLISION-kpiece.csv`: run, state, joint angles in degrees, unwrapped "
        "on the horn so that straight joint-space motions between rows are OMPL's), for "
        "timing with TOPP-RA under our limits (issue 20's motion-quality target).")
    lines.append("")
    return "\n".join(wrap(line) for line in lines)


def wrap(line):
    """A prose line wrapped as the rest of docs/benchmarks.md is; tables,
    headings and markers as they are."""
    if not line or line.startswith(("|", "#", "<!--")):
        return line
    return textwrap.fill(line, width=75, break_long_words=False, break_on_hyphens=False)


def write_section(section):
    text = DOC.read_text()
    lines = text.splitlines(keepends=True)
    start = next((i for i, l in enumerate(lines) if l.rstrip("\n") == HEADING), None)
    if start is not None:
        end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")),
                   len(lines))
    else:
        start = next((i for i, l in enumerate(lines) if l.startswith("## Trajectories")),
                     len(lines))
        end = start
    body = section if section.endswith("\n") else section + "\n"
    if end < len(lines) and not body.endswith("\n\n"):
        body += "\n"
    if start > 0 and not "".join(lines[:start]).endswith("\n\n"):
        body = "\n" + body
    DOC.write_text("".join(lines[:start]) + body + "".join(lines[end:]))


if __name__ == "__main__":
    main()
