#!/usr/bin/env python3
"""Side-by-side: swarm-opt against scipy's differential_evolution, pycma and pygmo on the same
shifted and rotated suite (crates/swarm-opt/src/suite.rs).

The script creates its own virtual environment (default `scripts/.venv-compare`), installs
numpy, scipy, cma and pygmo into it with pip, and re-runs itself there. pygmo is optional: if
pip finds no wheel for this Python, the script says so and runs the rest.

The functions are not re-derived: the script asks the crate's `cec_suite` example to export the
instances (bounds, shift o, orthogonal matrix R, offset c, optimum) as JSON and evaluates
f(x) = base(R (x - o) + c) from that file, the same formula as the crate. swarm-opt's own runs
come from the same example (`--json`), so one invocation measures both sides.

    python3 scripts/compare_swarm_opt.py --dims 10 --seeds 10
    python3 scripts/compare_swarm_opt.py --dims 10,30 --seeds 15 --swarm-json runs.json

Speed (the libraries' algorithms and options untouched): f is vectorised in numpy (one point or
a batch of rows, every reduction over the last axis); pycma gets its whole population in one
call (`parallel_objective`: the same samples, the same algorithm, since f never returns NaN and
pycma's per-point rejection sampling never triggers); scipy keeps immediate updating (one point
per call: `vectorized=True` would switch it to deferred updating); pygmo calls f per point from
C++. BLAS runs one thread (OPENBLAS/OMP/MKL_NUM_THREADS=1 unless set): on a loaded 2-core machine
OpenBLAS's threads made pycma's 30 x 30 eigendecompositions ~20x slower (cProfile of a 30 000-
evaluation run at D = 30: 4.3 s of 16 s CPU in `eigh`, 0.2 s with one thread; f itself 0.35 s).
Results are saved after every seed (`--out`), so a stopped run resumes; several processes, each
with its own `--algorithms`/`--functions` and `--out`, make one table with `--table-only --merge`:

    python3 scripts/compare_swarm_opt.py --dims 30 --seeds 5 --suite suite30.json \
        --swarm-json cec30.json --table-only --out pycma30.json --merge scipy30.json,pygmo30.json

Not part of `cargo test`. Settings of the external algorithms (each at the budget 10 000 * D,
run to the budget, no target stop):
  scipy-de     differential_evolution, defaults (best1bin, popsize 15, immediate updating,
               Latin hypercube init) except tol=0 (no early stop) and polish=False (the polish
               would spend evaluations beyond the budget); maxiter = budget / (15 D) - 1.
  pycma        cma.fmin2, x0 uniform in the box, sigma0 = 0.3 of the range, bounds by pycma's
               BoundTransform, IPOP (restarts=9, incpopsize=2), maxfevals = budget.
  pygmo-sade   pygmo.sade(variant=2 (rand/1/exp), variant_adptv=1 (jDE), ftol=xtol=0), pop 2 D.
  pygmo-de1220 pygmo.de1220 (self-adaptive variant choice, jDE adaptation), ftol=xtol=0, pop 2 D.
  pygmo-cmaes  pygmo.cmaes (no restarts), lambda = 4 + 3 ln D, sigma0 = 0.3, ftol=xtol=0,
               force_bounds=True.
A cell is successes/seeds (median error); success = error <= 1e-8.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import time

# One BLAS thread: pycma's eigendecomposition of a 30 x 30 matrix ran ~20x slower with OpenBLAS's
# default threads spinning on a loaded 2-core machine (cProfile: 3.5 ms against 0.2 ms per eigh).
# Set before numpy is first imported; it changes the speed, not the algorithms.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUCCESS = 1e-8


def ensure_venv(venv):
    """Create the venv, install the packages, re-exec inside it."""
    if os.environ.get("SWARM_COMPARE_IN_VENV") == "1":
        return
    py = os.path.join(venv, "bin", "python")
    if not os.path.exists(py):
        print(f"creating {venv}", file=sys.stderr)
        subprocess.check_call([sys.executable, "-m", "venv", venv])
        subprocess.check_call([py, "-m", "pip", "install", "-q", "--upgrade", "pip"])
        subprocess.check_call([py, "-m", "pip", "install", "-q", "numpy", "scipy", "cma"])
        rc = subprocess.call([py, "-m", "pip", "install", "-q", "pygmo"])
        if rc != 0:
            print("pygmo: pip found no installable wheel for this Python; "
                  "running without pygmo", file=sys.stderr)
    env = dict(os.environ, SWARM_COMPARE_IN_VENV="1")
    os.execve(py, [py] + sys.argv, env)


def base(name):
    """The base function, vectorised: `z` is one point (shape (D,)) or a batch (shape (m, D));
    every reduction runs over the last axis, so a batch costs one numpy call per term."""
    import numpy as np

    def sphere(z):
        return np.sum(z * z, axis=-1)

    def ellipsoid(z):
        n = z.shape[-1]
        w = 10.0 ** (6.0 * np.arange(n) / (n - 1))
        return (z * z) @ w

    def rosenbrock(z):
        a, b = z[..., :-1], z[..., 1:]
        return np.sum(100.0 * (b - a * a) ** 2 + (1.0 - a) ** 2, axis=-1)

    def rastrigin(z):
        return 10.0 * z.shape[-1] + np.sum(z * z - 10.0 * np.cos(2.0 * math.pi * z), axis=-1)

    def schwefel(z):
        return 418.9828872724338 * z.shape[-1] - np.sum(z * np.sin(np.sqrt(np.abs(z))), axis=-1)

    def ackley(z):
        n = z.shape[-1]
        return (-20.0 * np.exp(-0.2 * np.sqrt(np.sum(z * z, axis=-1) / n))
                - np.exp(np.sum(np.cos(2.0 * math.pi * z), axis=-1) / n) + 20.0 + math.e)

    def griewank(z):
        i = np.arange(1, z.shape[-1] + 1)
        return 1.0 + np.sum(z * z, axis=-1) / 4000.0 - np.prod(np.cos(z / np.sqrt(i)), axis=-1)

    def levy(z):
        w = 1.0 + (z - 1.0) / 4.0
        a, last = w[..., :-1], w[..., -1]
        mid = np.sum((a - 1.0) ** 2 * (1.0 + 10.0 * np.sin(math.pi * a + 1.0) ** 2), axis=-1)
        return (np.sin(math.pi * w[..., 0]) ** 2 + mid
                + (last - 1.0) ** 2 * (1.0 + np.sin(2.0 * math.pi * last) ** 2))

    def zakharov(z):
        s2 = np.sum(0.5 * np.arange(1, z.shape[-1] + 1) * z, axis=-1)
        return np.sum(z * z, axis=-1) + s2 ** 2 + s2 ** 4

    return locals()[name]


class Instance:
    def __init__(self, d):
        import numpy as np
        self.name = d["function"]
        self.dim = d["dimension"]
        self.lower = d["lower"]
        self.upper = d["upper"]
        self.shift = np.array(d["shift"])
        # z = R (x - o) + c, computed as (x - o) R^T + c so that rows of a batch transform at once.
        self.rot_t = np.ascontiguousarray(np.array(d["rotation"]).reshape(self.dim, self.dim).T)
        self.offset = d["offset"]
        self.fstar = d["optimum_value"]
        self.optimum = np.array(d["optimum"])
        self.base = base(self.name)
        got = self(d["check_x"])
        if abs(got - d["check_f"]) > 1e-9 * max(1.0, abs(d["check_f"])):
            sys.exit(f"{self.name}-{self.dim}: python gives {got}, the crate {d['check_f']}")
        batch = self.batch([d["check_x"], d["check_x"]])
        if any(abs(b - got) > 1e-12 * max(1.0, abs(got)) for b in batch):
            sys.exit(f"{self.name}-{self.dim}: the batch gives {batch}, one point {got}")

    def __call__(self, x):
        """f at one point (scipy and pygmo ask for one point per call)."""
        import numpy as np
        z = (np.asarray(x, dtype=float) - self.shift) @ self.rot_t + self.offset
        return float(self.base(z))

    def batch(self, xs):
        """f at every row of `xs` in one numpy call per term (pycma's whole population)."""
        import numpy as np
        z = (np.asarray(xs, dtype=float) - self.shift) @ self.rot_t + self.offset
        return self.base(z).tolist()

    def error(self, f):
        return max(f - self.fstar, 0.0)


class Counted:
    """Counts evaluations and keeps the best value seen (what each library reports differs)."""

    def __init__(self, f):
        self.f = f
        self.n = 0
        self.best = math.inf

    def __call__(self, x):
        self.n += 1
        v = self.f(x)
        if v < self.best:
            self.best = v
        return v

    def batch(self, xs):
        self.n += len(xs)
        vs = self.f.batch(xs)
        self.best = min(self.best, min(vs))
        return vs


def run_scipy(inst, seed, budget):
    from scipy.optimize import differential_evolution
    f = Counted(inst)
    d = inst.dim
    maxiter = max(budget // (15 * d) - 1, 1)
    differential_evolution(f, [(inst.lower, inst.upper)] * d, maxiter=maxiter, popsize=15,
                           tol=0, atol=0, polish=False, seed=seed)
    return inst.error(f.best), f.n


def run_pycma(inst, seed, budget):
    import warnings
    import numpy as np
    import cma
    f = Counted(inst)
    d = inst.dim
    rng = np.random.default_rng(seed)
    x0 = rng.uniform(inst.lower, inst.upper, d)
    opts = {"bounds": [inst.lower, inst.upper], "maxfevals": budget, "seed": seed + 1,
            "verbose": -9, "verb_log": 0, "verb_disp": 0, "tolfun": 1e-11, "tolx": 1e-11}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # parallel_objective: pycma asks for its whole population at once (the same samples,
        # the same algorithm as one call per point: our f never returns NaN, so pycma's
        # per-point rejection sampling never triggers either way).
        cma.fmin2(None, x0, 0.3 * (inst.upper - inst.lower), options=opts, restarts=9,
                  incpopsize=2, parallel_objective=f.batch)
    return inst.error(f.best), f.n


class PgProblem:
    def __init__(self, inst, counted):
        self.inst = inst
        self.f = counted

    def fitness(self, x):
        return [self.f(x)]

    def get_bounds(self):
        return ([self.inst.lower] * self.inst.dim, [self.inst.upper] * self.inst.dim)


def run_pygmo(which, inst, seed, budget):
    import pygmo as pg
    f = Counted(inst)
    d = inst.dim
    prob = pg.problem(PgProblem(inst, f))
    if which == "cmaes":
        pop = 4 + int(3 * math.log(d))
        gen = budget // pop - 1
        algo = pg.cmaes(gen=gen, sigma0=0.3, ftol=0, xtol=0, force_bounds=True, seed=seed)
    else:
        pop = 2 * d
        gen = budget // pop - 1
        if which == "sade":
            algo = pg.sade(gen=gen, variant=2, variant_adptv=1, ftol=0, xtol=0, seed=seed)
        else:
            algo = pg.de1220(gen=gen, ftol=0, xtol=0, seed=seed)
    population = pg.population(prob, pop, seed=seed)
    population = pg.algorithm(algo).evolve(population)
    # pygmo evaluates a deep copy of the problem: read its champion and counter.
    return inst.error(float(population.champion_f[0])), int(population.problem.get_fevals())


EXTERNAL = ["scipy-de", "pycma", "pygmo-sade", "pygmo-de1220", "pygmo-cmaes"]


def run_external(name, inst, seed, budget):
    if name == "scipy-de":
        return run_scipy(inst, seed, budget)
    if name == "pycma":
        return run_pycma(inst, seed, budget)
    return run_pygmo(name.split("-", 1)[1], inst, seed, budget)


def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def cell(errors):
    ok = sum(e <= SUCCESS for e in errors)
    return f"{ok}/{len(errors)} ({median(errors):.1e})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dims", default="10")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--functions", default="")
    ap.add_argument("--algorithms", default=",".join(EXTERNAL))
    ap.add_argument("--venv", default=os.path.join(ROOT, "scripts", ".venv-compare"))
    ap.add_argument("--suite", default="", help="instances JSON (default: export with cargo)")
    ap.add_argument("--swarm-json", default="",
                    help="swarm-opt runs from `cec_suite --json` (default: run it with cargo)")
    ap.add_argument("--swarm-threads", type=int, default=1)
    ap.add_argument("--table-only", action="store_true",
                    help="print the table from --out (and other --merge files) without running")
    ap.add_argument("--merge", default="", help="more results files (comma-separated) to read")
    ap.add_argument("--budget-per-dim", type=int, default=10_000,
                    help="evaluations per variable (CEC: 10 000; smaller only to try the script)")
    ap.add_argument("--out", default="compare_results.json",
                    help="external runs, rewritten after every cell (resumable)")
    args = ap.parse_args()
    ensure_venv(args.venv)

    dims = [int(d) for d in args.dims.split(",")]
    work = os.path.dirname(os.path.abspath(args.out))
    suite = args.suite or os.path.join(work, "swarm_suite.json")
    cargo = ["cargo", "run", "--release", "-q", "-p", "swarm-opt", "--example", "cec_suite", "--"]
    if not args.suite and not args.table_only:
        subprocess.check_call(cargo + ["--export", suite, "--dims", args.dims, "--seeds", "0"],
                              cwd=ROOT)
    instances = [Instance(d) for d in json.load(open(suite))]
    wanted = set(args.functions.split(",")) if args.functions else None
    instances = [i for i in instances if i.dim in dims and (wanted is None or i.name in wanted)]

    swarm_json = args.swarm_json or os.path.join(work, "swarm_runs.json")
    if not args.swarm_json and not args.table_only:
        t = time.time()
        subprocess.check_call(cargo + ["--dims", args.dims, "--seeds", str(args.seeds),
                                       "--threads", str(args.swarm_threads),
                                       "--json", swarm_json], cwd=ROOT)
        print(f"swarm-opt: {time.time() - t:.0f} s", file=sys.stderr)
    swarm = {}
    for r in json.load(open(swarm_json)):
        swarm.setdefault((r["function"], r["dimension"]), {})[r["algorithm"]] = r["errors"]

    try:
        import pygmo  # noqa: F401
        have_pygmo = True
    except ImportError:
        have_pygmo = False
        print("pygmo is not installed (no wheel for this Python): its columns are skipped",
              file=sys.stderr)
    external = [a for a in args.algorithms.split(",") if have_pygmo or not a.startswith("pygmo")]

    results = json.load(open(args.out)) if os.path.exists(args.out) else {}
    for extra in filter(None, args.merge.split(",")):
        results.update(json.load(open(extra)))
    for inst in instances if not args.table_only else []:
        budget = args.budget_per_dim * inst.dim
        for a in external:
            key = f"{inst.name}/{inst.dim}/{a}"
            r = results.setdefault(key, {"errors": [], "evaluations": [], "seconds": 0.0,
                                         "cpu_seconds": 0.0})
            # Seeds in order, each saved when done: a stopped run resumes at the next seed.
            for s in range(len(r["errors"]), args.seeds):
                t, c = time.time(), time.process_time()
                e, n = run_external(a, inst, s, budget)
                r["errors"].append(e)
                r["evaluations"].append(n)
                r["seconds"] += time.time() - t
                r["cpu_seconds"] = r.get("cpu_seconds", 0.0) + time.process_time() - c
                print(f"{key} seed {s}: error {e:.3e}, {n} evaluations, "
                      f"{time.process_time() - c:.1f} s CPU", file=sys.stderr, flush=True)
                with open(args.out, "w") as fh:
                    json.dump(results, fh)
            print(f"{key}: {cell(r['errors'])}, {r.get('cpu_seconds', 0.0):.0f} s CPU",
                  file=sys.stderr, flush=True)

    # The table: swarm-opt's best algorithm per cell (by successes, then median) against each
    # external one, and whether it matches or beats the best external median.
    header = ["function", "D", "best swarm-opt"] + external + ["swarm-opt ≥ best external"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    wins = 0
    cells = 0
    for inst in instances:
        own = swarm.get((inst.name, inst.dim), {})
        if not own:
            continue
        # The crate's best on the same seeds as the external columns (the first --seeds).
        own = {k: v[:args.seeds] for k, v in own.items()}
        best_name, best = min(own.items(), key=lambda kv: (-sum(e <= SUCCESS for e in kv[1]),
                                                           median(kv[1])))
        ext = {a: results[f"{inst.name}/{inst.dim}/{a}"]["errors"][:args.seeds] for a in external
               if results.get(f"{inst.name}/{inst.dim}/{a}", {}).get("errors")}
        if not ext:
            continue
        best_ext = min(median(v) for v in ext.values())
        m = median(best[:args.seeds])
        ok = m <= best_ext or (m <= SUCCESS and best_ext <= SUCCESS)
        wins += ok
        cells += 1
        row = [inst.name, str(inst.dim), f"{best_name} {cell(best[:args.seeds])}"]
        row += [cell(ext[a]) if a in ext else "—" for a in external]
        row.append("yes" if ok else "no")
        print("| " + " | ".join(row) + " |")
    print(f"\nswarm-opt's best matches or beats the best external median in {wins} of {cells} "
          f"cells (a tie: both medians ≤ 1e-8)")


if __name__ == "__main__":
    main()
