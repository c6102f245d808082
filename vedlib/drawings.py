"""Schematic figures of the paper (Figs 1–4, 6, 11) drawn from the records the computations use.

Every dimension that a record holds (span, auxiliary-beam height, damper sections, areas and
thicknesses, axle positions) is taken from it, so the drawing is the model that was run. What no
record holds (slab and girder depths, plate sizes, widths of the decks) is drawn with illustrative
proportions and said so in each docstring. Each function returns a matplotlib ``Figure``; damper
patches carry the gid ``"damper"`` and load arrows the gid ``"load"`` so that tests can count them.
"""
from __future__ import annotations

import numpy as np

__all__ = ["damper", "retrofit_configuration", "planar_model", "two_dof_model",
           "cross_section_vinival", "retrofitting_elements"]

_STEEL = "0.55"
_VE = "#d9a441"
_CONCRETE = "0.82"
_AUX = "#8fb3d9"


def _figure(w, h, ncols=1, **kw):
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, ncols, figsize=(w, h), **kw)
    for ax in np.atleast_1d(axes):
        ax.set_aspect("equal")
        ax.axis("off")
    return fig, axes


def _rect(ax, x, y, w, h, gid=None, **kw):
    from matplotlib.patches import Rectangle
    kw.setdefault("ec", "k")
    kw.setdefault("lw", 0.8)
    p = Rectangle((x, y), w, h, **kw)
    if gid:
        p.set_gid(gid)
    ax.add_patch(p)
    return p


def _dim(ax, p0, p1, text, offset=(0.0, 0.0), **kw):
    """A dimension line with arrows at both ends and ``text`` at its middle."""
    (x0, y0), (x1, y1) = p0, p1
    ax.annotate("", (x0, y0), (x1, y1), arrowprops=dict(arrowstyle="<->", lw=0.7))
    ax.text((x0 + x1) / 2 + offset[0], (y0 + y1) / 2 + offset[1], text, ha="center",
            va="center", fontsize=kw.pop("fontsize", 9), **kw)


def _pin(ax, x, y, size, roller=False):
    """A pinned (or roller) support under the point (x, y)."""
    from matplotlib.patches import Polygon
    ax.add_patch(Polygon([(x, y), (x - size, y - 1.4 * size), (x + size, y - 1.4 * size)],
                         closed=True, fc="w", ec="k", lw=0.8))
    yb = y - 1.4 * size
    if roller:
        for dx in (-0.5 * size, 0.5 * size):
            ax.add_patch(_circle(x + dx, yb - 0.25 * size, 0.25 * size))
        yb -= 0.5 * size
    ax.plot([x - 1.5 * size, x + 1.5 * size], [yb, yb], "k", lw=0.8)
    for xx in np.linspace(x - 1.4 * size, x + 1.2 * size, 6):
        ax.plot([xx, xx + 0.3 * size], [yb, yb - 0.4 * size], "k", lw=0.5)


def _circle(x, y, r):
    from matplotlib.patches import Circle
    return Circle((x, y), r, fc="w", ec="k", lw=0.8)


def _line(ax, xs, ys, horizontal=False, **kw):
    """Plot in (along, across) coordinates: vertical elements, or horizontal ones if asked."""
    kw.setdefault("color", "k")
    kw.setdefault("lw", 0.8)
    if horizontal:
        xs, ys = ys, xs
    ax.plot(xs, ys, **kw)


def _spring(ax, x, y0, y1, width, n=6, horizontal=False, **kw):
    """A zig-zag spring from (x, y0) to (x, y1) (vertical; horizontal: x is the height)."""
    L = y1 - y0
    ys = np.concatenate(([y0, y0 + 0.15 * L], np.linspace(y0 + 0.15 * L, y1 - 0.15 * L, 2 * n + 1),
                         [y1 - 0.15 * L, y1]))
    xs = np.full(ys.size, x, dtype=float)
    xs[2:-2] += width * np.array([0] + [(-1) ** k for k in range(2 * n - 1)] + [0])
    _line(ax, xs, ys, horizontal, lw=kw.get("lw", 0.8))


def _dashpot(ax, x, y0, y1, width, horizontal=False, **kw):
    """A dashpot from (x, y0) to (x, y1): cylinder on the first end, piston on the second."""
    L = y1 - y0
    lw = kw.get("lw", 0.8)
    yc0, yc1, yp = y0 + 0.3 * L, y0 + 0.65 * L, y0 + 0.55 * L
    _line(ax, [x, x], [y0, yc0], horizontal, lw=lw)
    _line(ax, [x - width, x - width, x + width, x + width], [yc1, yc0, yc0, yc1], horizontal, lw=lw)
    _line(ax, [x - 0.75 * width, x + 0.75 * width], [yp, yp], horizontal, lw=1.6 * lw)
    _line(ax, [x, x], [yp, y1], horizontal, lw=lw)


def _kelvin(ax, x, ends, width, labels=(None, None), gid=None, fontsize=9, horizontal=False):
    """A Kelvin element (spring ∥ dashpot) between (x, y0) and (x, y1), ``ends`` = (y0, y1),
    with a shaded box; ``labels`` (spring's, dashpot's) beside it.

    Horizontal: between (y0, x) and (y1, x), spring above, dashpot below.
    """
    y0, y1 = ends
    ktext, ctext = labels
    L = y1 - y0
    hz = horizontal
    _line(ax, [x, x], [y0, y0 + 0.12 * L], hz)
    _line(ax, [x, x], [y1 - 0.12 * L, y1], hz)
    ya, yb = y0 + 0.12 * L, y1 - 0.12 * L
    _line(ax, [x - width, x + width], [ya, ya], hz)
    _line(ax, [x - width, x + width], [yb, yb], hz)
    _spring(ax, x + width if hz else x - width, ya, yb, 0.35 * width, n=4, horizontal=hz)
    _dashpot(ax, x - width if hz else x + width, ya, yb, 0.35 * width, horizontal=hz)
    bx, by, bw, bh = x - 1.6 * width, ya - 0.04 * L, 3.2 * width, yb - ya + 0.08 * L
    if hz:
        bx, by, bw, bh = by, bx, bh, bw
    box = _rect(ax, bx, by, bw, bh, gid=gid, fc=_VE, alpha=0.25, lw=0.0)
    mid = (ya + yb) / 2
    for text, side in ((ktext, -1), (ctext, 1)):
        if not text:
            continue
        if hz:
            ax.text(mid, x - side * 1.8 * width, text, ha="center", va="bottom" if side < 0 else "top",
                    fontsize=fontsize)
        else:
            ax.text(x + side * 1.8 * width, mid, text, ha="left" if side > 0 else "right",
                    va="center", fontsize=fontsize)
    return box


# ------------------------------------------------------------------------------------------
def damper(retrofit):
    """Fig. 1: a viscoelastic damper, VE layers bonded to steel plates, deformed in shear.

    Two VE layers of thickness h_VED between a central plate (pulled by the deck) and two outer
    plates (held by the auxiliary beam); the undeformed layers are dashed. h_VED and S are those of
    ``retrofit.dampers[0]``; the plates' sizes and the shear are illustrative.

    Parameters
    ----------
    retrofit : vedlib.retrofit.Retrofit

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Polygon
    d = retrofit.dampers[0]
    fig, ax = _figure(6.0, 4.2)
    H, t, h, D = 1.0, 0.12, 0.22, 0.18      # layer height, plate, layer thickness, shear (drawing)
    xs = [0.0, t + h, 2 * t + 2 * h]        # plate left edges: outer, central, outer
    for i, x in enumerate(xs):
        dy = D if i == 1 else 0.0
        top = 1.35 if i == 1 else 1.12
        bot = -0.12 if i == 1 else -0.35
        _rect(ax, x, bot + dy, t, top - bot, fc=_STEEL)
    for j in range(2):                      # the two layers, sheared by D
        x0, x1 = (t, t + h) if j == 0 else (2 * t + h, 2 * t + 2 * h)
        inner_is_right = j == 0
        dl, dr = (0.0, D) if inner_is_right else (D, 0.0)
        p = Polygon([(x0, dl), (x1, dr), (x1, H + dr), (x0, H + dl)], closed=True, fc=_VE,
                    ec="k", lw=0.8)
        p.set_gid("ve_layer")
        ax.add_patch(p)
        ax.add_patch(Polygon([(x0, 0), (x1, 0), (x1, H), (x0, H)], closed=True, fill=False,
                             ls="--", ec="0.3", lw=0.6))
    xc = t + h + t / 2
    ax.annotate("", (xc, 1.35 + D + 0.35), (xc, 1.35 + D), arrowprops=dict(arrowstyle="->", lw=1.2))
    ax.text(xc + 0.05, 1.35 + D + 0.3, r"$F_D$  (to the deck)", fontsize=9, va="center")
    for x in (t / 2, 2 * t + 2 * h + t / 2):
        ax.annotate("", (x, -0.35 - 0.3), (x, -0.35), arrowprops=dict(arrowstyle="->", lw=1.0))
    ax.text(2 * t + 2 * h + t, -0.6, r"$F_D/2$ each (to the auxiliary beam)", fontsize=9,
            va="center")
    _dim(ax, (t, -0.06), (t + h, -0.06), "", fontsize=8)
    ax.text(-0.05, -0.06, rf"$h_{{VED}}$ = {d.thickness * 1e3:.1f} mm", ha="right", va="center", fontsize=9)
    _dim(ax, (2 * t + 2 * h + 0.02, H + D), (2 * t + 2 * h + 0.02, H), "", fontsize=8)
    ax.text(2 * t + 2 * h + t + 0.05, H + D / 2, r"$D$: elongation, $\gamma = D/h_{VED}$ (Eq. 8)",
            fontsize=9, va="center")
    ax.text(-0.05, 0.8, "steel\nplates", ha="right", va="center", fontsize=8)
    ax.text(t + h / 2, 0.55, "VE", ha="center", va="center", fontsize=8)
    ax.text(2 * t + 1.5 * h, 0.55, "VE", ha="center", va="center", fontsize=8)
    n = len(retrofit.dampers)
    ax.set_title(f"Viscoelastic damper (shear)   S = {d.shear_area:g} m²  (total shear area of "
                 rf"the layers),  $h_{{VED}}$ = {d.thickness * 1e3:.1f} mm" "\n"
                 f"{n} damper(s) in the record; material: {retrofit.material.name}", fontsize=9)
    ax.set_xlim(-0.8, 2.2)
    ax.set_ylim(-0.9, 2.1)
    return fig


# ------------------------------------------------------------------------------------------
def retrofit_configuration(deck, retrofit, slab=0.30, girder=0.60):
    """Fig. 2: elevation and cross-section of the deck with the auxiliary beam and the VEDs.

    The span ``deck.length``, the auxiliary beam's height ``retrofit.section_height`` and the damper
    sections ``retrofit.positions`` are the records'; the slab thickness ``slab`` [m], the
    girders' depth ``girder`` [m] and all widths are illustrative (the paper gives none).

    Parameters
    ----------
    deck : vedlib.beams.Beam
    retrofit : vedlib.retrofit.Retrofit
    slab, girder : float
        Illustrative slab thickness and girder depth below the slab [m].

    Returns
    -------
    matplotlib.figure.Figure
    """
    L = deck.length
    h = retrofit.section_height if retrofit.section_height is not None else 0.1 * L
    gap = 0.12                                           # drawn gap for the dampers [m]
    fig, (ax, bx) = _figure(12.0, 4.0, ncols=2, gridspec_kw=dict(width_ratios=[2.4, 1.4]))
    # elevation
    y_slab = 0.0
    _rect(ax, 0, y_slab, L, slab, fc=_CONCRETE)
    _rect(ax, 0, y_slab - girder, L, girder, fc="none", ls="--", ec="0.4")
    top_aux = y_slab - gap
    _rect(ax, 0.25, top_aux - h, L - 0.5, h, fc=_AUX)
    for x in retrofit.positions:
        _rect(ax, x - 0.15, top_aux, 0.3, gap, gid="damper", fc=_VE)
    ya = top_aux - h
    for side in (0, 1):                                  # abutments: seat + wall under the deck
        x_seat, x_wall = (-1.0, -1.0) if side == 0 else (L - 0.45, L - 0.15)
        _rect(ax, x_seat, ya - 1.0, 1.45, 1.0, fc="0.92", hatch="///", ec="0.3")
        _rect(ax, x_wall, ya, 1.15, -girder - ya, fc="0.92", hatch="///", ec="0.3")
    _dim(ax, (0, slab + 0.35), (L, slab + 0.35), f"L = {L:.2f} m", offset=(0, 0.22))
    _dim(ax, (L + 1.2, top_aux), (L + 1.2, ya), f"h = {h:.2f} m", offset=(0.75, 0))
    ax.text(L / 2, slab / 2, "deck slab", ha="center", va="center", fontsize=8)
    ax.text(L * 0.2, -girder / 2, "girders (behind)", ha="center", va="center", fontsize=7,
            color="0.35")
    ax.text(L * 0.25, top_aux - 0.7 * h, "auxiliary beam", ha="center", va="center", fontsize=8)
    for x in retrofit.positions:
        ax.annotate("VED", (x, top_aux + gap / 2), (x + 1.0, top_aux - 0.45 * h),
                    fontsize=8, arrowprops=dict(arrowstyle="-", lw=0.6))
    ax.text(-0.3, ya - 0.5, "abutment", ha="center", va="center", fontsize=7)
    ax.set_xlim(-1.2, L + 2.4)
    ax.set_ylim(ya - 1.1, slab + 0.9)
    ax.set_title("Elevation", fontsize=10)
    # cross-section: slab, four girders, two auxiliary members between the inner girders
    B = 4.0
    _rect(bx, -B / 2, 0, B, slab, fc=_CONCRETE)
    gx = np.array([-1.6, -0.55, 0.55, 1.6])
    for x in gx:
        _rect(bx, x - 0.12, -girder, 0.24, girder, fc=_CONCRETE)
    n_members = 2
    for x in np.linspace(-0.27, 0.27, n_members):
        _i_section(bx, x, -gap, h, 0.32)
        _rect(bx, x - 0.08, -gap, 0.16, gap, gid="damper_section", fc=_VE)
    _dim(bx, (B / 2 + 0.3, -gap), (B / 2 + 0.3, -gap - h), f"h = {h:.2f} m", offset=(0.5, 0))
    bx.set_xlim(-B / 2 - 0.2, B / 2 + 1.3)
    bx.set_ylim(ya - 1.1, slab + 0.9)
    bx.set_title("Cross-section (illustrative widths)", fontsize=10)
    fig.suptitle(f"Retrofit configuration: {retrofit.name or 'retrofit'} on {deck.name or 'deck'}",
                 fontsize=10)
    return fig


def _i_section(ax, xc, ytop, h, b, gid=None):
    """An I section of height h [m], flange width b [m], top at ytop, centred at xc."""
    tf, tw = 0.12 * h, 0.18 * b
    _rect(ax, xc - b / 2, ytop - tf, b, tf, fc=_AUX, gid=gid)
    _rect(ax, xc - tw / 2, ytop - h + tf, tw, h - 2 * tf, fc=_AUX)
    _rect(ax, xc - 0.65 * b, ytop - h, 1.3 * b, tf, fc=_AUX)


# ------------------------------------------------------------------------------------------
def planar_model(deck, retrofit, train=None, t=0.0, speed=220.0 / 3.6):
    """Fig. 3: the planar model: two simply supported beams linked by VEDs, moving loads on top.

    The deck (top) and the auxiliary beam (bottom) span ``deck.length``; VEDs sit at
    ``retrofit.positions``; the axles of ``train`` on the span at time ``t`` [s] are drawn at
    x_j = v t − p_j (the first axle enters at t = 0, p_j its distance behind the first one).
    Vertical distances are illustrative.

    Parameters
    ----------
    deck : vedlib.beams.Beam
    retrofit : vedlib.retrofit.Retrofit
    train : vedlib.trains.Train, optional
        If omitted, one load P_j is drawn at midspan.
    t : float
        Time [s].
    speed : float
        v [m/s].

    Returns
    -------
    matplotlib.figure.Figure
    """
    L = deck.length
    fig, ax = _figure(10.0, 4.0)
    yB, yb, s = 0.0, -1.6, 0.18
    ax.plot([0, L], [yB, yB], "k", lw=3.0)
    ax.plot([0, L], [yb, yb], color="#2c6aa6", lw=3.0)
    for y in (yB, yb):
        _pin(ax, 0.0, y - 0.05, s)
        _pin(ax, L, y - 0.05, s, roller=True)
    ax.text(-0.35, yB + 0.05, "main beam (deck)\n" + r"$m_B,\ E_BI_B,\ \zeta_B$", ha="right",
            va="center", fontsize=8)
    ax.text(-0.35, yb + 0.05, "auxiliary beam\n" + r"$m_b,\ E_bI_b,\ \zeta_b$", ha="right",
            va="center", fontsize=8, color="#2c6aa6")
    for i, x in enumerate(retrofit.positions):
        _kelvin(ax, x, (yb + 0.05, yB - 0.05), 0.16, gid="damper")
        ax.text(x + 0.35, (yB + yb) / 2, f"VED {i + 1}\n$x_{{D{i + 1}}}$ = {x:.2f} m",
                fontsize=8, va="center")
    if train is None:
        xs, P = np.array([L / 2]), None
    else:
        xj = speed * t - np.asarray(train.axle_positions)
        on = (xj >= 0.0) & (xj <= L)
        xs, P = xj[on], np.asarray(train.axle_loads)[on]
    for x in xs:
        a = ax.annotate("", (x, yB + 0.04), (x, yB + 0.75),
                        arrowprops=dict(arrowstyle="-|>", lw=1.2, color="#b22222"))
        a.set_gid("load")
    if xs.size:
        lab = r"$P_j$" if P is None else f"$P_j$ = {P[0] / 1e3:.0f} kN"
        ax.text(xs.max() + 0.1, yB + 0.8, lab, fontsize=9, color="#b22222")
    ax.annotate("", (L * 0.35 + 1.2, yB + 1.15), (L * 0.35, yB + 1.15),
                arrowprops=dict(arrowstyle="-|>", lw=1.0))
    name = "" if train is None else f"{train.name}, "
    ax.text(L * 0.35 + 1.35, yB + 1.15, f"v ({name}{speed * 3.6:.0f} km/h, t = {t:.3f} s): "
            r"$x_j = vt - p_j$", fontsize=8, va="center")
    _dim(ax, (0, yb - 0.55), (L, yb - 0.55), f"L = {L:.2f} m", offset=(0, -0.15))
    ax.annotate("", (0.9, yb - 0.95), (0, yb - 0.95), arrowprops=dict(arrowstyle="-|>", lw=0.8))
    ax.text(0.95, yb - 0.95, "X", fontsize=8, va="center")
    ax.set_xlim(-2.6, L + 0.8)
    ax.set_ylim(yb - 1.2, yB + 1.4)
    ax.set_title(f"Planar model: {len(retrofit.dampers)} VED(s), "
                 f"{xs.size} load(s) on the span", fontsize=10)
    return fig


# ------------------------------------------------------------------------------------------
def two_dof_model(deck=None, retrofit=None, kelvin=None):
    """Fig. 4: the equivalent 2-DOF system of the first modes of deck and auxiliary beam.

    Modal masses M_B = m_B L/2 and M_b = m_b L/2 hang from the fixed reference by (K_B, C_B) and
    (K_b, C_b) and are linked by the Kelvin damper (K_D, C_D) of Eq. (11); the deck carries the
    harmonic load P(t) = P_0 cos(ω_f t) of Eq. (18). With ``deck`` and ``retrofit`` (and
    ``kelvin = (G_E [Pa], η [-])`` for K_D, C_D) the labels also show the values of their
    `vedlib.twodof.TwoDofSystem`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure(7.5, 3.8)
    ground = 0.0
    # fixed reference
    ax.plot([-1.8, 6.2], [ground, ground], "k", lw=1.0)
    for xx in np.linspace(-1.8, 6.0, 32):
        ax.plot([xx, xx + 0.2], [ground, ground - 0.2], "k", lw=0.5)
    val = {}
    if deck is not None and retrofit is not None:
        from .twodof import TwoDofSystem
        s = TwoDofSystem.of(deck, retrofit, kelvin)
        val.update(MB=s.M_B, KB=s.K_B, CB=s.C_B, Mb=s.M_b, Kb=s.K_b, Cb=s.C_b)
        if kelvin is not None:
            val.update(KD=s.K_D, CD=s.C_D)

    def lab(sym, key, unit, scale=1.0):
        return sym if key not in val else f"{sym}\n= {val[key] / scale:.3g} {unit}"

    # both masses on their own Kelvin supports; the damper (K_D, C_D) links them
    xB, xb, w, yB = 0.0, 4.4, 0.95, 2.0
    for x, fc, sym, key, unit in ((xB, _CONCRETE, r"$M_B = m_BL/2$", "MB", "t"),
                                  (xb, _AUX, r"$M_b = m_bL/2$", "Mb", "t")):
        _rect(ax, x - w, yB, 2 * w, 0.9, fc=fc, lw=1.0)
        ax.text(x, yB + 0.45, lab(sym, key, unit, 1e3), ha="center", va="center", fontsize=8)
    _kelvin(ax, xB, (ground, yB), 0.3, (lab(r"$K_B$", "KB", "MN/m", 1e6),
                                        lab(r"$C_B$", "CB", "kN s/m", 1e3)), fontsize=8)
    _kelvin(ax, xb, (ground, yB), 0.3, (lab(r"$K_b$", "Kb", "MN/m", 1e6),
                                        lab(r"$C_b$", "Cb", "kN s/m", 1e3)), fontsize=8)
    box = _kelvin(ax, yB + 0.45, (xB + w, xb - w), 0.22,
                  (lab(r"$K_D$", "KD", "MN/m", 1e6), lab(r"$C_D$", "CD", "kN s/m", 1e3)),
                  gid="damper", fontsize=8, horizontal=True)
    box.set_alpha(0.45)
    ax.annotate("", (xB, yB + 0.9), (xB, yB + 1.6),
                arrowprops=dict(arrowstyle="-|>", color="#b22222", lw=1.2))
    ax.text(xB + 0.1, yB + 1.5, r"$P_0\cos(\omega_f t)$", ha="left", fontsize=9, color="#b22222")
    for x, s, ha in ((xB - w - 0.25, r"$\xi_B$", "right"), (xb + w + 0.25, r"$\xi_b$", "left")):
        ax.annotate("", (x, yB + 0.1), (x, yB + 0.8), arrowprops=dict(arrowstyle="<-", lw=0.8))
        ax.text(x + (-0.1 if ha == "right" else 0.1), yB + 0.45, s, ha=ha, va="center",
                fontsize=10)
    ax.text((xB + xb) / 2, yB + 1.55, "VED (Kelvin, Eq. 11)", ha="center", va="bottom",
            fontsize=7, color="0.3")
    ax.set_xlim(-2.7, 7.0)
    ax.set_ylim(-0.4, yB + 1.9)
    ax.set_title("Equivalent 2-DOF system in modal coordinates (first modes)", fontsize=10)
    return fig


# ------------------------------------------------------------------------------------------
def cross_section_vinival(deck):
    """Fig. 6: cross-section of the Vinival bridge: four independent decks.

    The outer decks carry the sidewalks, the two inner ones a ballasted track each; the less
    eccentric inner deck is the one modelled (highlighted). The paper gives no cross-section
    dimensions: every width and depth drawn here is illustrative; only the span, mass and
    rigidity in the labels come from the ``deck`` record.

    Parameters
    ----------
    deck : vedlib.beams.Beam

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _figure(10.0, 3.6)
    widths = (1.6, 4.2, 4.2, 1.6)                       # illustrative [m]
    kinds = ("sidewalk", "track", "track", "sidewalk")
    depth, joint = 0.7, 0.06
    x = 0.0
    for i, (b, k) in enumerate(zip(widths, kinds)):
        modelled = i == 1
        _rect(ax, x, 0, b, depth, fc="#c9dcef" if modelled else _CONCRETE,
              lw=1.6 if modelled else 0.8, gid="deck")
        if k == "track":
            from matplotlib.patches import Polygon
            xm = x + b / 2 + (0.1 if i == 1 else 0.4)   # track axis, slightly eccentric
            ax.add_patch(Polygon([(x + 0.3, depth), (x + b - 0.3, depth), (xm + 1.5, depth + 0.5),
                                  (xm - 1.5, depth + 0.5)], closed=True, fc="#bfa98a", ec="k",
                                 lw=0.6, hatch=".."))
            _rect(ax, xm - 1.3, depth + 0.5, 2.6, 0.12, fc="0.45")
            for dx in (-0.72, 0.72):
                _rect(ax, xm + dx - 0.04, depth + 0.62, 0.08, 0.1, fc="k")
            ax.plot([xm, xm], [depth - 0.1, depth + 1.1], "k-.", lw=0.6)
            ax.text(xm, depth + 1.15, "track axis", ha="center", fontsize=7)
        else:
            _rect(ax, x + 0.1, depth, b - 0.2, 0.15, fc="0.9")
            _rect(ax, (x + b - 0.1) if i == 3 else x, depth, 0.1, 1.0, fc="0.6")
            ax.text(x + b / 2, depth / 2, "sidewalk\ndeck", ha="center", va="center", fontsize=7)
        x += b + joint
    ax.text(widths[0] + joint + widths[1] / 2, depth / 2,
            f"deck modelled\n$m_B$ = {deck.mass_per_length:.0f} kg/m, "
            f"$EI_B$ = {deck.flexural_rigidity / 1e9:.3g} GN m²", ha="center", va="center",
            fontsize=7)
    ax.set_xlim(-0.3, x + 0.2)
    ax.set_ylim(-0.4, 2.1)
    ax.set_title(f"Cross-section of the bridge (schematic, widths illustrative); simply supported "
                 f"span L = {deck.length:.2f} m", fontsize=10)
    return fig


# ------------------------------------------------------------------------------------------
def retrofitting_elements(deck, retrofit, family=None):
    """Fig. 11: the retrofitting elements: auxiliary I members and VEDs, with their data.

    Left: elevation of one auxiliary member over the span with the VED sections. Right: the
    members' cross-section under the deck with A(h), I(h) of ``family`` at h =
    ``retrofit.section_height`` (labels only) and the dampers' S, h, position and material.
    The I shape's proportions are illustrative.

    Parameters
    ----------
    deck : vedlib.beams.Beam
    retrofit : vedlib.retrofit.Retrofit
    family : vedlib.sections.SectionFamily, optional
        The section family of the auxiliary beam (default ``sections.load()``, the one of the
        bundled retrofits).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from . import sections
    fam = sections.load() if family is None else family
    L = deck.length
    h = retrofit.section_height
    if h is None:
        raise ValueError("retrofit.section_height must be set (a retrofit built from a section "
                         "family), got None")
    A, I = float(fam.area(h)), float(fam.second_moment(h))
    fig, (ax, bx) = _figure(11.0, 3.8, ncols=2, gridspec_kw=dict(width_ratios=[2.6, 1.4]))
    gap = 0.12
    _rect(ax, 0, 0, L, 0.25, fc=_CONCRETE, ls="--", alpha=0.6)
    _rect(ax, 0, -gap - h, L, h, fc=_AUX)
    _pin(ax, 0.0, -gap - h, 0.18)
    _pin(ax, L, -gap - h, 0.18, roller=True)
    for i, dd in enumerate(retrofit.dampers):
        _rect(ax, dd.position - 0.2, -gap, 0.4, gap, fc=_VE, gid="damper")
        ax.annotate(f"VED {i + 1}: x = {dd.position:.2f} m\nS = {dd.shear_area:g} m², "
                    rf"$h_{{VED}}$ = {dd.thickness * 1e3:.1f} mm", (dd.position, -gap / 2),
                    (dd.position + 0.6, 0.75), fontsize=8,
                    arrowprops=dict(arrowstyle="-", lw=0.6))
    _dim(ax, (0, -gap - h - 0.55), (L, -gap - h - 0.55), f"L = {L:.2f} m", offset=(0, -0.18))
    _dim(ax, (-0.45, -gap), (-0.45, -gap - h), f"h = {h:.2f} m", offset=(-0.55, 0))
    ax.text(L / 2, -gap - h / 2, f"{fam.n_members} auxiliary members (elevation)", ha="center",
            va="center", fontsize=8)
    ax.text(L * 0.15, 0.125, "deck", ha="center", va="center", fontsize=7)
    ax.set_xlim(-1.6, L + 0.6)
    ax.set_ylim(-gap - h - 1.0, 1.4)
    # section
    _rect(bx, -1.2, 0, 2.4, 0.25, fc=_CONCRETE, alpha=0.6)
    xs = np.linspace(-0.4, 0.4, fam.n_members) if fam.n_members > 1 else [0.0]
    for x in xs:
        _i_section(bx, x, -gap, h, 0.4, gid="member")
        _rect(bx, x - 0.1, -gap, 0.2, gap, fc=_VE)
    bx.text(1.45, -0.1, f"{fam.name}, h = {h:.2f} m\nper member:\n"
            f"  A(h) = {A:.3f} m²\n  I(h) = {I:.4f} m⁴\n"
            f"E_b = {fam.youngs_modulus / 1e9:.0f} GPa, ζ_b = {fam.damping_ratio:.0%}\n"
            f"VED material:\n  {retrofit.material.name}", fontsize=7.5, va="top")
    bx.set_xlim(-1.3, 3.6)
    bx.set_ylim(-gap - h - 1.0, 1.4)
    fig.suptitle(f"Retrofitting elements ({retrofit.name or 'retrofit'}): "
                 f"{len(retrofit.dampers)} VED(s), total S = {retrofit.total_shear_area:g} m²",
                 fontsize=10)
    return fig
