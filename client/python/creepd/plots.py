"""The paper's figures from a job's results, with matplotlib (no display
needed: each function draws on a new matplotlib.figure.Figure, or on the
axes given, and saves it when path is given).  Each returns (fig, ax); the
lines drawn are the data, unscaled, so that a caller (or a test) can read
them back from ax.lines.

  plot_profiles   u_x(z) (or another profile field) of each inclination of a
                  sweep, log velocity against height (Fig. 2)
  plot_collapse   u_x/u_x(z_c) against mu/mu_c of every bin of every angle,
                  with the flow-branch power law (Fig. 3B)
  plot_hillslope  elevation against distance from the divide at each
                  snapshot, the end and the exact steady state (Fig. 5)
"""
import numpy as np
from matplotlib.figure import Figure


def _axes(ax):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=(6, 4.5), layout="constrained")
    return fig, fig.add_subplot()


def _done(fig, path):
    if path is not None:
        fig.savefig(path, dpi=120)


def plot_profiles(ds, field="u_x_m_s", perturbation=0, ax=None, path=None):
    """One line per inclination: field (x, log scale for a velocity) against
    the bin height z_m (y), at perturbation index `perturbation`."""
    fig, ax = _axes(ax)
    units = ds[field].attrs.get("units", "")
    for i, theta in enumerate(ds["theta"].values):
        z = ds["z_m"].values[i, perturbation]
        v = ds[field].values[i, perturbation]
        keep = np.isfinite(z) & np.isfinite(v)
        ax.plot(v[keep], z[keep], marker=".", label="%g deg" % theta)
    if field.startswith("u_x"):  # creep to flow spans decades, both signs near the floor
        ax.set_xscale("symlog", linthresh=1e-9)
    ax.set_xlabel("%s (%s)" % (field, units))
    ax.set_ylabel("z (m)")
    ax.legend(title="theta", fontsize="small")
    _done(fig, path)
    return fig, ax


def plot_collapse(result, ax=None, path=None):
    """result: the job's result JSON (Client.result).  Points (mu/mu_c,
    u/u_c) of the first perturbation amplitude, and, when beta was fitted,
    A (x - 1)^beta over the points it was fitted on."""
    fig, ax = _axes(ax)
    col = result["collapse"]
    pts = np.array([p for p in col["points"] if None not in p], dtype=float).reshape(-1, 2)
    ax.plot(pts[:, 0], pts[:, 1], linestyle="none", marker="o", markersize=3, label="bins")
    fit = col.get("flow_fit") or {}
    if fit.get("beta") is not None and fit.get("log_A") is not None:
        x_lo = fit.get("x_lo", 1.05)
        x = np.linspace(x_lo, max(pts[:, 0].max(), x_lo * 1.01), 50)
        ax.plot(x, np.exp(fit["log_A"]) * (x - 1) ** fit["beta"],
                label="beta = %.2f" % fit["beta"])
    ax.set_yscale("log")
    ax.set_xlabel("mu / mu_c")
    ax.set_ylabel("u_x / u_x(z_c)")
    ax.axvline(1.0, color="grey", linewidth=0.5)
    ax.legend(fontsize="small")
    _done(fig, path)
    return fig, ax


def plot_hillslope(ds, ax=None, path=None):
    """ds: a landscape dataset (creepd.open_dataset).  z against x at each
    snapshot time, the final profile and (dashed) the exact steady state."""
    fig, ax = _axes(ax)
    x = ds["x"].values
    for k, t in enumerate(ds["time"].values):
        ax.plot(x, ds["z_m"].values[k], label="t = %.3g yr" % t)
    ax.plot(x, ds["z_final_m"].values, color="black", label="final")
    if "z_steady_m" in ds:
        ax.plot(x, ds["z_steady_m"].values, color="black", linestyle="--", label="exact steady state")
    ax.set_xlabel("distance from the divide x (m)")
    ax.set_ylabel("elevation z (m)")
    ax.legend(fontsize="small")
    _done(fig, path)
    return fig, ax
