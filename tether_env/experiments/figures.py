"""Report-quality figures of the analyses (matplotlib, Agg backend, PNG).

- `plot_stability`: the stability diagram, wave amplitude against wave frequency with every
  Floquet tongue shaded (one colour per kind), the closed-form principal tongue, the
  breaking and slack limits, the test conditions marked by the simulated verdict and,
  optionally, time-domain onset amplitudes;
- `plot_rao`: linear frequency-domain RAO magnitudes, one panel per channel;
- `plot_sweep`: harmonic RAO and sub-harmonic pseudo-RAO against the wave frequency, one
  axis per channel in the paper's normalisation, ablations overlaid, the frequency-domain
  RAO as a line;
- `plot_irregular`: wave and response spectra, the cross-spectral RAO against the linear
  one, and the coherence.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tether_env.experiments.plots import pyplot, save_figure

TONGUE_COLOURS = {"principal_pitch": "tab:red", "second_pitch": "tab:orange",
                  "surge": "tab:blue", "second_surge": "tab:cyan",
                  "combination": "tab:purple"}
CHANNEL_LABELS = {"pitch": "pitch θ2", "surge": "surge X", "heave": "heave Z",
                  "tether_angle": "tether angle θ1", "tension": "tension T"}


def _colour(label: str) -> str:
    if label in TONGUE_COLOURS:
        return TONGUE_COLOURS[label]
    return "tab:brown" if label.startswith("pitch") else "tab:olive"


def _nan(values) -> np.ndarray:
    return np.array([np.nan if v is None else v for v in values], float)


def plot_stability(diagram: dict, path, cases=None, onsets=None, orbits=None,
                   title: str = "") -> Path:
    """Stability diagram of `stability.stability_diagram` output (arrays or JSON lists):
    the whole frequency range on top, the principal pitch tongue enlarged below.

    cases: [{name, omega, amplitude, subharmonic_ratio (None: not simulated)}];
    onsets: [{omega, amplitude}] time-domain onset amplitudes (m); orbits: [{omega,
    amplitude}] onset of the Floquet analysis about the simulated periodic orbit (m).
    """
    plt = pyplot()
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=(11, 11), layout="constrained",
                                   height_ratios=(1.3, 1))
    _draw_stability(ax, diagram, cases, onsets, orbits)
    _draw_stability(zoom, diagram, cases, onsets, orbits)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=8)
    w = np.asarray(diagram["omega"], float)
    lim = np.asarray(diagram["breaking_limit"], float)
    fl = _nan(diagram["critical_amplitude"]["floquet"])
    cf = _nan(diagram["critical_amplitude"]["closed_form"])
    ax.set(ylim=(0, np.nanmax(lim) * 100 * 1.03))
    w1 = diagram.get("natural_frequencies", {}).get("pitch")
    if w1:
        sel = (w >= 1.7 * w1) & (w <= 2.25 * w1)
        floor = np.nanmin(np.concatenate([fl[sel], cf[sel], [np.inf]])) if sel.any() else np.inf
        if np.isfinite(floor):
            zoom.set(xlim=(1.7 * w1, min(2.25 * w1, w[-1])), ylim=(0, 3.0 * floor * 100))
    zoom.set_title("principal pitch tongue (enlarged)", fontsize=10)
    ax.set_title(title or f"{diagram.get('floater', '')} stability diagram "
                          f"({diagram.get('model', 'full')}, {diagram.get('tether', 'elastic')}"
                          f" tether)")
    return save_figure(fig, path)


def _draw_stability(ax, diagram, cases, onsets, orbits=None) -> None:
    w = np.asarray(diagram["omega"], float)
    fl = _nan(diagram["critical_amplitude"]["floquet"])
    cf = _nan(diagram["critical_amplitude"]["closed_form"])
    lim = np.asarray(diagram["breaking_limit"], float)
    slack = np.asarray(diagram["slack_amplitude"], float)
    labels = [lab or "" for lab in diagram["floquet_label"]]
    cm = 100.0
    seen = set()
    i = 0
    while i < w.size:  # shade each contiguous run of one label between a_c and the limit
        if not np.isfinite(fl[i]):
            i += 1
            continue
        j = i
        while j + 1 < w.size and np.isfinite(fl[j + 1]) and labels[j + 1] == labels[i]:
            j += 1
        lo, hi = max(i - 1, 0), min(j + 1, w.size - 1)
        xs = w[i:j + 1]
        if j == i:  # a single grid point: widen to half the neighbouring spacing
            xs = np.array([0.5 * (w[lo] + w[i]), 0.5 * (w[i] + w[hi])])
            ys = np.full(2, fl[i])
            ls = np.interp(xs, w, lim)
        else:
            ys, ls = fl[i:j + 1], lim[i:j + 1]
        lab = labels[i]
        group = lab if lab in TONGUE_COLOURS else (
            "pitch, order >= 3" if lab.startswith("pitch") else "surge, order >= 3")
        ax.fill_between(xs, ys * cm, ls * cm, color=_colour(lab), alpha=0.35, lw=0,
                        label=(f"unstable (Floquet): {group.replace('_', ' ')}"
                               if group not in seen else None))
        ax.plot(xs, ys * cm, color=_colour(lab), lw=1.2)
        seen.add(group)
        i = j + 1
    ax.plot(w, cf * cm, "k--", lw=1.5, label="closed form a_c (principal pitch tongue)")
    ax.plot(w, lim * cm, color="0.3", lw=2, label="breaking limit (Miche)")
    ax.plot(w, slack * cm, color="0.5", ls=":", lw=1.5,
            label="linear tension reaches zero (slack)")
    nf = diagram.get("natural_frequencies", {})
    for key, txt in (("pitch", "2ω1"), ("surge", "2ω2")):
        if key in nf and nf[key] and w[0] <= 2 * nf[key] <= w[-1]:
            ax.axvline(2 * nf[key], color="0.6", lw=0.8, ls="-.")
            ax.text(2 * nf[key], 0.97, f" {txt}", transform=ax.get_xaxis_transform(),
                    va="top", fontsize=9, color="0.3")
    if cases:
        styles = {"dominant": dict(marker="o", mfc="tab:red", mec="k", ms=9,
                                   label="test case: sub-harmonic > harmonic (simulated)"),
                  "present": dict(marker="o", mfc="gold", mec="k", ms=9,
                                  label="test case: sub-harmonic > 10 % of harmonic"),
                  "none": dict(marker="o", mfc="white", mec="k", ms=9,
                               label="test case: no sub-harmonic (simulated)"),
                  "unsimulated": dict(marker="x", color="k", ms=8, label="test case")}
        used = set()
        for c in cases:
            r = c.get("subharmonic_ratio")
            kind = ("unsimulated" if r is None else "dominant" if r > 1 else
                    "present" if r > 0.1 else "none")
            st = dict(styles[kind])
            lab = st.pop("label")
            ax.plot([c["omega"]], [c["amplitude"] * cm], ls="none",
                    label=lab if kind not in used else None, zorder=5, clip_on=True, **st)
            used.add(kind)
            ax.annotate(c.get("name", ""), (c["omega"], c["amplitude"] * cm),
                        textcoords="offset points", xytext=(5, 5), fontsize=8,
                        annotation_clip=True)
    if onsets:
        ow = [o["omega"] for o in onsets if o.get("amplitude") is not None]
        oa = [o["amplitude"] * cm for o in onsets if o.get("amplitude") is not None]
        ax.plot(ow, oa, "D", mfc="tab:green", mec="k", ms=7, ls="none", zorder=6,
                label="time-domain onset (bisection)")
    if orbits:
        ow = [o["omega"] for o in orbits if o.get("amplitude") is not None]
        oa = [o["amplitude"] * cm for o in orbits if o.get("amplitude") is not None]
        ax.plot(ow, oa, "+", color="k", ms=12, mew=2, ls="none", zorder=7,
                label="Floquet about the simulated orbit (2nd order incl.)")
    ax.set(xlim=(w[0], w[-1]), xlabel="wave frequency ω (rad/s)",
           ylabel="wave amplitude a (cm)")
    ax.grid(alpha=0.3)


def plot_rao(rao: dict, path, natural=None, title: str = "") -> Path:
    """Magnitudes of `linear.rao` output, one panel per channel."""
    plt = pyplot()
    w = np.asarray(rao["omega"], float)
    units = {"pitch": "rad/m", "surge": "m/m", "heave": "m/m", "tether_angle": "rad/m",
             "tension": "N/m"}
    fig, axes = plt.subplots(3, 2, figsize=(10, 9), constrained_layout=True)
    for ax, ch in zip(axes.flat, units, strict=False):
        ax.plot(w, np.asarray(rao[ch], float), lw=1.5, label=f"|{ch}| per unit wave amplitude")
        ax.set(xlabel="wave frequency ω (rad/s)", ylabel=f"{CHANNEL_LABELS[ch]} ({units[ch]})",
               yscale="log")
        for key, txt in (("pitch", "ω1"), ("surge", "ω2")):
            if natural and natural.get(key):
                ax.axvline(natural[key], color="0.5", ls="--", lw=0.8)
                ax.text(natural[key], 0.95, f" {txt}", transform=ax.get_xaxis_transform(),
                        va="top", fontsize=8)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes.flat[-1].axis("off")
    axes.flat[-1].text(0.05, 0.6, "linear frequency-domain model\n(simulator linearised about "
                                  "rest,\nsame damping as the time domain)", fontsize=10)
    fig.suptitle(title or "RAO")
    return save_figure(fig, path)


def plot_sweep(sweeps: dict, path, linear=None, natural=None, title: str = "") -> Path:
    """sweeps: {label: `sweep.normalised` dict}; linear: `sweep.linear_normalised` dict."""
    plt = pyplot()
    chans = ("pitch", "surge", "heave", "tension", "tether_angle")
    ylabels = {"pitch": "pitch / (k a) (rad/rad)", "surge": "surge / a (m/m)",
               "heave": "heave / a (m/m)", "tension": "tension / (ρ g A_w a) (N/N)",
               "tether_angle": "tether angle / (k a) (rad/rad)"}
    fig, axes = plt.subplots(3, 2, figsize=(11, 10), constrained_layout=True)
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange"]
    for ax, ch in zip(axes.flat, chans, strict=False):
        if linear is not None:
            ax.plot(linear["omega"], linear[ch], color="0.4", lw=1.2,
                    label="linear RAO (frequency domain)")
        for (lab, d), col in zip(sweeps.items(), colours, strict=False):
            order = np.argsort(d["omega"])
            w = np.asarray(d["omega"])[order]
            ax.plot(w, np.asarray(d[ch]["harmonic"])[order], "o-", color=col, ms=6, lw=0.8,
                    label=f"harmonic RAO ({lab})")
            ax.plot(w, np.asarray(d[ch]["subharmonic"])[order], "s--", color=col, mfc="white",
                    ms=6, lw=0.8, label=f"sub-harmonic pseudo-RAO ({lab})")
        if natural and natural.get("pitch"):
            for x, txt in ((natural["pitch"], "ω1"), (2 * natural["pitch"], "2ω1")):
                ax.axvline(x, color="0.6", ls="--", lw=0.8)
                ax.text(x, 0.97, f" {txt}", transform=ax.get_xaxis_transform(), va="top",
                        fontsize=8)
        ax.set(xlabel="wave frequency ω (rad/s)", ylabel=ylabels[ch])
        ax.grid(alpha=0.3)
    handles, labs = axes.flat[0].get_legend_handles_labels()
    axes.flat[-1].axis("off")
    axes.flat[-1].legend(handles, labs, loc="center", fontsize=9)
    fig.suptitle(title or "regular-wave sweep: RAO and sub-harmonic pseudo-RAO")
    return save_figure(fig, path)


def plot_irregular(result: dict, path, title: str = "") -> Path:
    """`irregular.analyse_irregular` output: spectra, cross-spectral RAO and coherence."""
    plt = pyplot()
    sp = result["spectra"]
    w = np.asarray(sp["omega"], float)
    fig, axes = plt.subplots(3, 2, figsize=(11, 10), constrained_layout=True)
    ax = axes[0, 0]
    ax.plot(w, sp["wave"], label="wave, measured (Welch)")
    if sp.get("wave_target") is not None:
        ax.plot(w, _nan(sp["wave_target"]), "k--", lw=1, label="wave, target spectrum")
    ax.set(xlabel="ω (rad/s)", ylabel="S_η (m² s/rad)", title="wave spectrum")
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    band = result["subharmonic_band"]["band"]
    ax.semilogy(w, sp["pitch"], label="pitch response")
    ax.axvspan(band[0], band[1], color="tab:red", alpha=0.15,
               label="sub-harmonic band [0.8, 1.2] ω1")
    ax.set(xlabel="ω (rad/s)", ylabel="S_θ2 (rad² s/rad)", title="pitch response spectrum")
    ax.legend(fontsize=8)
    for ax, ch, unit in ((axes[1, 0], "pitch", "rad/m"), (axes[1, 1], "surge", "m/m"),
                         (axes[2, 0], "tension", "N/m"), (axes[2, 1], "tether_angle",
                                                          "rad/m")):
        r = result["spectral_rao"][ch]
        wave = np.asarray(sp["wave"], float)
        sel = wave >= 1e-3 * wave.max()  # no wave energy: the estimate is noise over noise
        ax.plot(np.asarray(r["omega"])[sel], np.asarray(r["magnitude"], float)[sel], ".",
                ms=3, label="cross-spectral |H| (S_η > 0.1 % of peak)")
        ax.plot(r["omega"], r["linear"], "k-", lw=1.2, label="linear RAO")
        ax.set(xlabel="ω (rad/s)", ylabel=f"|{ch}| ({unit})", yscale="log")
        tw = ax.twinx()
        tw.plot(r["omega"], _nan(r["coherence"]), color="tab:green", lw=0.7, alpha=0.7,
                label="coherence γ²")
        tw.set(ylim=(0, 1.05), ylabel="coherence γ² (-)")
        h1, l1 = ax.get_legend_handles_labels()
        h2, l2 = tw.get_legend_handles_labels()
        ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="lower left")
        ax.grid(alpha=0.3)
    fig.suptitle(title or f"{result.get('floater', '')} irregular waves: Hs "
                          f"{result.get('hs', float('nan')):.3g} m, Tp "
                          f"{result.get('tp', float('nan')):.3g} s")
    return save_figure(fig, path)


def plot_sea(report, path) -> Path:
    """Target spectrum vs the series' Welch estimate, and the elevation series, to PNG."""
    from tether_env.waves import spectra

    plt = pyplot()
    dt = report.payload["dt"]
    omega, est = spectra.welch_spectrum(report.eta, dt)
    est = spectra.smooth_spectrum(omega, est)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7))
    target = report.target
    top = 3.0 * 2 * np.pi / report.payload["tp_spectrum"]
    if isinstance(target, spectra.RegularWave):
        ax1.axvline(target.omega, color="C0", label=f"target: regular wave, "
                                                    f"a = {target.amplitude:.3g} m")
    elif target is not None:
        w = np.linspace(1e-3, max(top, omega[1]), 2000)
        ax1.plot(w, target.density(w), color="C0", label="target spectrum")
    ax1.plot(omega, est, color="C1", label="estimated from the series (Welch, smoothed)")
    ax1.set_xlim(0, top)
    ax1.set_xlabel("circular frequency ω (rad/s)")
    ax1.set_ylabel("S(ω) (m² s/rad)")
    ax1.set_title(f"{report.payload['spectrum']}: Hs {report.payload['hs_series']:.3g} m "
                  f"(target {report.payload['hs_spectrum']:.3g} m)")
    ax1.legend()
    ax2.plot(report.t, report.eta, lw=0.5, color="C0", label="η(t) at x = 0")
    ax2.set_xlabel("time t (s)")
    ax2.set_ylabel("surface elevation η (m)")
    ax2.legend(loc="upper right")
    fig.tight_layout()
    return save_figure(fig, path, dpi=110)


def plot_memory(db, ss, path) -> Path:
    """Radiation memory of a database: K(t), A(w) and B(w) from BEM against the fitted
    state space, one column per fitted term."""
    from tether_env.hydro import radiation

    plt = pyplot()
    terms = [t for t in ss.terms if t.order]
    t = np.linspace(0.0, 5.0, 2001)
    k_bem = radiation.retardation(db, t, ss.omega_cut)
    k_ss = ss.kernel(t)
    w = db.omega[db.omega <= ss.omega_cut]
    wf = np.linspace(w[0], w[-1], 600)
    a_ss, b_ss = ss.frequency_response(wf)
    fig, axes = plt.subplots(3, len(terms), figsize=(3.6 * len(terms), 8), squeeze=False)
    for col, term in enumerate(terms):
        i, j = term.i, term.j
        ax = axes[0, col]
        ax.plot(t, k_bem[:, i, j], label="from BEM B(w)")
        ax.plot(t, k_ss[:, i, j], "--", label=f"state space (order {term.order})")
        ax.set(title=term.name, xlabel="t (s)", ylabel="K(t)")
        ax = axes[1, col]
        ax.plot(w, db.added_mass[db.omega <= ss.omega_cut, i, j], ".", label="BEM A(w)")
        ax.plot(wf, ss.a_inf[i, j] + a_ss[:, i, j], label="A(inf) + state space")
        ax.axhline(ss.a_inf[i, j], color="k", lw=0.5)
        ax.set(xlabel="w (rad/s)", ylabel="A(w)")
        ax = axes[2, col]
        ax.plot(w, db.radiation_damping[db.omega <= ss.omega_cut, i, j], ".", label="BEM")
        ax.plot(wf, b_ss[:, i, j], label="state space")
        ax.set(xlabel="w (rad/s)", ylabel="B(w)")
        for ax in axes[1:, col]:
            ax.axvspan(*ss.omega_band, color="0.9", zorder=0)
    axes[0, 0].legend(fontsize=7)
    axes[1, 0].legend(fontsize=7)
    fig.suptitle(f"{db.floater}: radiation memory ({ss.n_states} states; "
                 f"grey: band of the error check)")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return save_figure(fig, path, dpi=110)
