"""Which input moves the forearm's peak bone strain? A parameter study from Python.

Runs the study scenarios/studies/forearm_active_lhs.yaml (64 Latin-hypercube
samples of bone modulus, biceps strength and tendon compliance, docs/studies.md)
with sinew.sweep, then ranks the parameters by Spearman's rank correlation
with a metric and draws each parameter against it with matplotlib.

Run from the repository root (after `pip install ./crates/sinew-python pandas matplotlib`):

    python examples/python/sweep_sensitivity.py --jobs 2
    python examples/python/sweep_sensitivity.py --study tests/fixtures/studies/forearm_short_study.yaml   # 8 runs, seconds

Completed runs are reused when the study is run again into the same folder.
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import sinew  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--study", default=str(ROOT / "scenarios/studies/forearm_active_lhs.yaml"))
    p.add_argument("--out", default=None, help="study folder (default out/<study stem>)")
    p.add_argument("--jobs", type=int, default=None, help="worker threads (default: one per core)")
    p.add_argument("--metric", default="forearm.max_principal_strain", help="a column of runs.csv (docs/studies.md)")
    args = p.parse_args()

    table = sinew.sweep(args.study, jobs=args.jobs, out=args.out)
    done = table[table["status"] == "completed"]
    parameters = [c for c in table.columns if c.startswith(("model.", "scenario."))]
    print(f"{len(done)} of {len(table)} runs completed")

    # Spearman's rho: the Pearson correlation of the ranks (pandas' "spearman").
    rho = {q: done[q].corr(done[args.metric], method="spearman") for q in parameters}
    for q, r in sorted(rho.items(), key=lambda kv: -abs(kv[1])):
        print(f"  rho = {r:+.3f}  {q}")

    fig, axes = plt.subplots(1, len(parameters), figsize=(4.0 * len(parameters), 3.6), squeeze=False)
    for ax, q in zip(axes[0], parameters):
        ax.scatter(done[q], done[args.metric], s=12)
        ax.set_xlabel(q, fontsize=8)
        ax.set_title(f"Spearman rho = {rho[q]:+.2f}", fontsize=9)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(args.metric)
    fig.tight_layout()
    out = pathlib.Path(args.out or pathlib.Path("out") / pathlib.Path(args.study).stem)
    fig.savefig(out / "sensitivity_python.png", dpi=120)
    print(out / "sensitivity_python.png")


if __name__ == "__main__":
    main()
