"""Wall time of sinew.run against the `sinew run` command on the same scenario.

    python tools/bench_python_overhead.py [--bin target/release/sinew] [--scenario scenarios/forearm_active.yaml] [--repeats 5]

Alternates the two (the command first), each writing the same files (plots
included, no live publication), and prints the medians and the overhead of
the Python call over the command. The command's time includes its process
start, the Python call's its conversion of the results to arrays; both load
the scenario and model themselves. Wall times on a shared machine vary: see
BENCHMARKS.md for the load a figure was taken under.
"""

import argparse
import os
import resource
import statistics
import subprocess
import tempfile
import time

import sinew


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", default=os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "release", "sinew"))
    p.add_argument("--scenario", default="scenarios/forearm_active.yaml")
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    cli, py, cpu, cli_cpu = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            t, r = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run([args.bin, "run", args.scenario, "--out", f"{tmp}/cli", "--quiet", "--no-publish"], check=True, stdout=subprocess.DEVNULL)
            cli.append(time.perf_counter() - t)
            r2 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cli_cpu.append(r2.ru_utime + r2.ru_stime - r.ru_utime - r.ru_stime)
            t, c = time.perf_counter(), time.process_time()
            sinew.run(args.scenario, out=f"{tmp}/py")
            py.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
    m_cli, m_py = statistics.median(cli), statistics.median(py)
    print(f"sinew run (command): median {m_cli:.3f} s wall, {statistics.median(cli_cpu):.3f} s CPU over {args.repeats}: {', '.join(f'{x:.3f}' for x in cli)}")
    print(f"sinew.run (Python):  median {m_py:.3f} s wall, {statistics.median(cpu):.3f} s CPU: {', '.join(f'{x:.3f}' for x in py)}")
    print(f"overhead of sinew.run over the command: {100 * (m_py / m_cli - 1):+.1f} % wall, "
          f"{100 * (statistics.median(cpu) / statistics.median(cli_cpu) - 1):+.1f} % CPU")


if __name__ == "__main__":
    main()
