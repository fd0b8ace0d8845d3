"""Top view of both trajectories and the translation error over time, to a PNG (Agg)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)


def plot(result, path, title=""):
    s = result["_series"]
    fig, (ax_top, ax_err) = plt.subplots(1, 2, figsize=(12, 5))
    ax_top.plot(s["gt_pos"][:, 0], s["gt_pos"][:, 1], "k-", lw=1.5, label="ground truth")
    ax_top.plot(s["est_pos"][:, 0], s["est_pos"][:, 1], "r--", lw=1.0,
                label="estimate ({})".format("SE(3) aligned" if result["align"] == "se3"
                                             else "not aligned"))
    ax_top.plot(s["gt_pos"][0, 0], s["gt_pos"][0, 1], "go", label="start")
    ax_top.set_xlabel("x (m)")
    ax_top.set_ylabel("y (m)")
    ax_top.set_aspect("equal", adjustable="datalim")
    ax_top.grid(True, alpha=0.3)
    ax_top.legend(loc="best")
    ax_top.set_title("top view")
    t = s["stamps"] - s["stamps"][0]
    ax_err.plot(t, s["ate"], "b-", lw=1.0)
    ax_err.axhline(result["ate_rmse_m"], color="r", ls=":",
                   label="RMSE {:.3f} m".format(result["ate_rmse_m"]))
    ax_err.set_xlabel("time (s)")
    ax_err.set_ylabel("translation error (m)")
    ax_err.grid(True, alpha=0.3)
    ax_err.legend(loc="best")
    ax_err.set_title("ATE over time")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
