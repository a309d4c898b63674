"""The paper's Figures 3-7 from Python, with matplotlib.

A. Barhorst and L. Schovanec, "A Hybrid Approach to Stress Analysis in
Skeletal Systems" (Texas Tech University): the forearm with a 10 kg load,

- Fig. 3, 4: released from the horizontal without stimulation (ballistic):
  the elbow angle q1(t) and the tip displacement u2(l, t);
- Fig. 5, 6: hanging, the biceps stimulated maximally for 0.25 s (active):
  the same two quantities;
- Fig. 7: the strain along the link during the active run, at several times.

Run from the repository root (after `pip install ./crates/sinew-python matplotlib`):

    python examples/python/paper_figures.py --out out/paper_figures

The strain of Fig. 7 is the paper's displacement-based surface strain
eps = -c w''(x) (column `curvature_strain` of strain_profiles.csv,
docs/outputs.md); `--recovered` plots the strain recovered from the internal
loads instead (`surface_strain`, what `sinew run`'s strain_profiles.png shows).
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sinew  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def time_figure(path, t, y, ylabel, title):
    """One quantity against time [s]."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(t, y, lw=1.2)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def strain_figure(path, profiles, field, n_curves=8):
    """Strain along the link [-] against x [m] at up to `n_curves` times spread over the run."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    strain = profiles[field]
    picks = np.unique(np.linspace(0, len(profiles.time) - 1, n_curves).round().astype(int))
    for i in picks:
        ax.plot(profiles.x, strain[i], lw=1.0, label=f"t = {profiles.time[i]:.2f} s")
    ax.set_xlabel("position along the forearm x [m]")
    ax.set_ylabel(f"strain [-] ({field})")
    ax.set_title("Fig. 7: strain along the link, active case")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="out/paper_figures", help="directory for the runs and the PNGs")
    p.add_argument("--recovered", action="store_true", help="Fig. 7 with the strain recovered from the internal loads")
    args = p.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    ballistic = sinew.run(ROOT / "scenarios/forearm_ballistic.yaml", out=out / "forearm_ballistic", plots=False)
    active = sinew.run(ROOT / "scenarios/forearm_active.yaml", out=out / "forearm_active", plots=False)

    figures = [
        ("fig3_ballistic_joint_angle.png", ballistic, "elbow.q", 1.0, "joint angle q1 [rad]", "Fig. 3: joint angle, ballistic case"),
        ("fig4_ballistic_tip_displacement.png", ballistic, "forearm.tip_deflection", 1e3, "tip displacement u2(l, t) [mm]", "Fig. 4: tip displacement, ballistic case"),
        ("fig5_active_joint_angle.png", active, "elbow.q", 1.0, "joint angle q1 [rad]", "Fig. 5: joint angle, active case"),
        ("fig6_active_tip_displacement.png", active, "forearm.tip_deflection", 1e3, "tip displacement u2(l, t) [mm]", "Fig. 6: tip displacement, active case"),
    ]
    for name, result, column, scale, ylabel, title in figures:
        time_figure(out / name, result.time, result[column] * scale, ylabel, title)
        print(out / name)
    field = "surface_strain" if args.recovered else "curvature_strain"
    strain_figure(out / "fig7_active_strain_profiles.png", active.strain_profiles["forearm"], field)
    print(out / "fig7_active_strain_profiles.png")


if __name__ == "__main__":
    main()
