"""Benchmarks of the Python package against the Rust library (figures for the README).

    python python/bench.py [--grid 1000] [--skip-ray]

1. ``Design.equilibria()`` per call against ``find_equilibria`` timed inside Rust on the same
   design: the binding's overhead per call (target: under 2 µs).
2. ``stablegrasp.sweep`` of grid × grid designs (10^6 by default: Rph 60-250 mm × Robj 10-60 mm,
   θ2ML = 0.78 rad) against the Rust library's time for the same designs
   (``cargo run --release --example sweep_bench``; target: within 1.3x).
3. The Ray sweep's overhead per chunk on a local cluster (``ray.init(num_cpus=2)``).

Each figure is the best of several runs (the machine may be shared).
"""

import argparse
import re
import subprocess
import sys
import timeit
from pathlib import Path

# This script sits beside the package's sources (python/stablegrasp, without the built native
# module): import the installed package instead.
sys.path = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import numpy as np  # noqa: E402

import stablegrasp as sg  # noqa: E402
from stablegrasp import _core  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def best(f, repeat):
    times = []
    for _ in range(repeat):
        times.append(f())
    return min(times)


def bench_equilibria(calls=20000, repeat=7):
    print("1. equilibria() per call")
    cases = {
        "Fig. 5 finger (2 equilibria)": sg.Design(),
        "Fig. 6 finger (3 equilibria)": sg.Design(theta2_ml=None, K=70, theta2_0=0.4),
        "straight phalanx (1 equilibrium)": sg.Design(Rph=float("inf")),
    }
    for name, d in cases.items():
        py = best(lambda: timeit.timeit(lambda: d.equilibria(other_contacts=False), number=calls) / calls, repeat)
        rust = best(lambda: _core._rust_equilibria_seconds(d, calls), repeat)
        print(
            "   %-34s Python %7.2f µs  Rust %7.2f µs  overhead %5.2f µs"
            % (name, py * 1e6, rust * 1e6, (py - rust) * 1e6)
        )


def grid(n):
    rph, robj = np.meshgrid(np.linspace(60.0, 250.0, n), np.linspace(10.0, 60.0, n), indexing="ij")
    return {"Rph": rph.ravel(), "Robj": robj.ravel()}


def bench_sweep(n, repeat=3):
    print("2. sweep of %d designs" % (n * n))
    designs = grid(n)
    base = sg.Design(theta2_ml=0.78)

    def run():
        t = timeit.default_timer()
        out = sg.sweep(designs, base=base)
        return timeit.default_timer() - t, out

    py, out = min((run() for _ in range(repeat)), key=lambda r: r[0])
    grasps = int(np.count_nonzero(~np.isnan(out["stable_y"])))
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--example", "sweep_bench"], cwd=REPO, check=True
    )
    text = subprocess.run(
        [str(REPO / "target" / "release" / "examples" / "sweep_bench"), str(n)],
        capture_output=True, text=True, check=True,
    ).stdout
    rust = float(re.search(r"best of 3: ([0-9.]+) s", text).group(1))
    rust_grasps = int(re.search(r"(\d+) stable grasps", text).group(1))
    print("   Python %.2f s (%d stable grasps)  Rust %.2f s (%d)  ratio %.2f"
          % (py, grasps, rust, rust_grasps, py / rust))


def bench_ray(chunks=200):
    import ray

    import stablegrasp.distributed as distributed

    print("3. Ray sweep, local cluster of 2 CPUs")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        designs = {"Robj": np.linspace(15.0, 60.0, chunks)}
        distributed.sweep(designs, chunk_size=1, progress=False)  # warm the workers up

        def tiny():
            t = timeit.default_timer()
            distributed.sweep(designs, chunk_size=1, progress=False)
            return timeit.default_timer() - t

        local = best(lambda: timeit.timeit(lambda: sg.sweep(designs), number=1), 3)
        far = best(tiny, 3)
        print("   %d chunks of 1 design: %.3f s (local sweep %.4f s): %.2f ms per chunk"
              % (chunks, far, local, (far - local) / chunks * 1e3))
        big = grid(300)
        t = timeit.default_timer()
        sg.sweep(big)
        here = timeit.default_timer() - t
        t = timeit.default_timer()
        distributed.sweep(big, chunk_size=10_000, progress=False)
        there = timeit.default_timer() - t
        print("   90,000 designs in 9 chunks: Ray %.2f s, local %.2f s" % (there, here))
    finally:
        ray.shutdown()


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=1000, help="sweep grid × grid designs")
    parser.add_argument("--skip-ray", action="store_true")
    args = parser.parse_args()
    bench_equilibria()
    bench_sweep(args.grid)
    if not args.skip_ray:
        bench_ray()
