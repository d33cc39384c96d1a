"""floating: a body lighter than water floating in a still tank, DEM-MPS
Models 1-4 (--set model=1..4), a disc or a box d wide and d/2 high (--set
shape=disc|box), of density ratio --set density_ratio=R, d / l0 = --set
d_over_l0=N; --set offset=F releases it F d above its draft (heave).  With
R > 1 (Models 3 and 4) the body rests on the floor on a host contact (--set
every=N DEM steps per MPS step).  examples/floating/README.md.

Metrics:
  draft_archimedes   the draft at which the body's weight equals the weight of
                     the water it displaces, from its own cells (the body's
                     lattice points' squares of side l0; the exact disc for
                     Models 2 and 3), m
  draft              the water level minus the body's bottom, mean over the
                     second half of the run, m.  The level is the mean, over
                     the lattice columns farther than d from the body's
                     centre, of the highest water particle plus l0/2
  draft_rel_err      draft / draft_archimedes - 1
  drift_l0           the largest horizontal excursion of the body's centre, in l0
  heave_period       the period of the body's vertical oscillation about its
                     final mean, from its upward zero crossings before the
                     waves it radiates come back from the tank's ends
                     (2 (length/2 - d/2) / sqrt(g h)), s; None without two
  heave_period_ref   the natural heave period of linear potential flow,
                     2 pi sqrt((m + a33) / (rho g B)), for the half-immersed
                     disc (density ratio 0.5) only: m the body's mass and B
                     its waterline beam from its own cells (d for Models 2
                     and 3), a33 = rho pi B^2 / 8 the added mass of a
                     half-immersed circular cylinder of that beam in the
                     high-frequency (rigid free surface) limit (Korotkin
                     2009, Added Masses of Ship Structures, section 5.5);
                     None otherwise.  An estimate: the added mass at the
                     heave frequency is not the high-frequency one
  heave_period_rel_err  heave_period / heave_period_ref - 1
  heave_decay        the ratio of successive heave amplitudes (peak to peak)
  contact_rel_err    (resting, R > 1) the contacts' vertical force on the body,
                     mean over the second half of the run, over its weight in
                     water (M - rho V) g, minus 1; V the cells the water sees
                     (clusters) or the disc (Models 2 and 3)
"""
import math
import os

import mpsdem_run as R

D, RHO, G, DEPTH = 0.04, 1000.0, 9.81, 0.12
SPHERES = (2, 3)


def variables(quick):
    # the quick variant: 2 s at d = 8 l0 (l0 = 5 mm)
    return {"t_end": 2.0 if quick else 4.0, "d_over_l0": 8, "default_scheme": "MPS-HS-HL-ECS-GC-DS",
            "default_kernel": "wendland"}


def check(variables_, round_shape="disc", resting=True):
    """Bad settings, before anything runs: an error message, or None.
    round_shape: the name of the round body (disc in 2D, sphere in 3D);
    resting: whether a density ratio above 1 (a body on the floor) is a case."""
    try:
        ratio = float(variables_.get("density_ratio", 0.5))
    except ValueError:
        return "density_ratio must be a number, e.g. --set density_ratio=0.5"
    if ratio <= 0.0 or (ratio >= 1.0 and not resting):
        wanted = ("a positive number (below 1 it floats, above 1 it rests on the floor)" if resting
                  else "a number between 0 and 1 (a floating body)")
        return (f"density_ratio {ratio:g}: give the body's density over the water's, {wanted}, "
                "e.g. --set density_ratio=0.5")
    model = int(float(variables_.get("model", 1)))
    if model not in (1, 2, 3, 4):
        return f"model {model}: the DEM-MPS models are 1, 2, 3 and 4"
    if ratio > 1.0 and model not in (3, 4):
        return "a body heavier than water rests on a host contact: use model 3 or 4"
    shape = variables_.get("shape", round_shape)
    if shape not in (round_shape, "box"):
        return f"shape '{shape}': give --set shape={round_shape} or --set shape=box"
    if shape == "box" and model in SPHERES:
        return f"models 2 and 3 couple host spheres: a box needs model 1 or 4 (--set shape={round_shape})"
    return None


def submerged_area(cells, l0, level):
    """Area of the squares of side l0 centred at cells' heights below level."""
    return sum(l0 * min(max(level - (y - 0.5 * l0), 0.0), l0) for y in cells)


def segment_area(radius, h):
    """Area of a disc of this radius below a line h above its lowest point."""
    c = min(max(h - radius, -radius), radius)
    return radius * radius * math.acos(-c / radius) + c * math.sqrt(radius * radius - c * c)


def archimedes_draft(area_below, area_needed, top):
    """The depth below which area_below(depth) = area_needed, by bisection."""
    lo, hi = 0.0, top
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if area_below(mid) < area_needed else (lo, mid)
    return 0.5 * (lo + hi)


def levels(path, l0, x_body):
    """{step: water level} from the water dump (see the module's doc)."""
    out = {}
    for step, cols in R.read_dump_steps(path):
        top = {}
        for x, y in zip(cols["x"], cols["y"]):
            k = int(math.floor(x / l0))
            if abs((k + 0.5) * l0 - x_body) > D:
                top[k] = max(top.get(k, -1e9), y)
        if top:
            out[step] = sum(top.values()) / len(top) + 0.5 * l0
    return out


def crossings(ts, ys):
    """Times where ys crosses zero upwards, linearly interpolated."""
    return [ts[k] - ys[k] * (ts[k + 1] - ts[k]) / (ys[k + 1] - ys[k])
            for k in range(len(ys) - 1) if ys[k] < 0.0 <= ys[k + 1]]


def resting_metrics(m, rows, body, model, l0, dt, t_end):
    """A body on the floor: its contacts against its weight in water."""
    cells = [t for t in body["type"] if int(t) == 4]
    volume = math.pi * D * D / 4.0 if model in SPHERES else len(cells) * l0 * l0
    mass = sum(body["mass"])
    weight = (mass - RHO * volume) * G
    late = [r[5] for r in rows if r[0] * dt >= 0.5 * t_end]
    m["contact_force"] = sum(late) / len(late)
    m["submerged_weight"] = weight
    m["contact_rel_err"] = m["contact_force"] / weight - 1.0
    m["drift_l0"] = max(abs(r[1] - rows[0][1]) for r in rows) / l0
    m["max_speed"] = max(math.hypot(r[3], r[4]) for r in rows if r[0] * dt >= 0.5 * t_end)
    return m


def metrics(rundir, variables_, log):
    ratio = float(variables_.get("density_ratio", 0.5))
    model = int(float(variables_.get("model", 1)))
    shape = variables_.get("shape", "disc")
    l0 = D / float(variables_["d_over_l0"])
    dt = float(variables_.get("dt_mps", 0.1 * l0 / 0.5)) / float(variables_.get("every", 1))
    t_end = float(variables_["t_end"])
    m = {"model": model, "shape": shape, "density_ratio": ratio, "d_over_l0": D / l0}
    rows = R.read_ave_time(os.path.join(rundir, "series.dat"))
    if not rows or rows[-1][0] * dt < t_end - 0.02:   # the run did not reach its end
        return m
    x0, y0 = rows[0][1], rows[0][2]
    # the body at the start: its bottom and the depth that carries its weight
    body = R.read_dump_steps(os.path.join(rundir, "body.dump"))[0][1]
    if ratio > 1.0:
        return resting_metrics(m, rows, body, model, l0, dt, t_end)
    if model in SPHERES:
        radius = 0.5 * D
        bottom0 = y0 - radius
        need = ratio * math.pi * radius * radius
        draft_a = archimedes_draft(lambda h: segment_area(radius, h), need, 2.0 * radius)
        beam, mass = D, need * RHO
    else:
        cells = [y for y, t in zip(body["y"], body["type"]) if int(t) == 4]
        bottom0 = min(cells) - 0.5 * l0
        need = ratio * len(cells) * l0 * l0
        top = max(cells) + 0.5 * l0 - bottom0
        draft_a = archimedes_draft(lambda h: submerged_area(cells, l0, bottom0 + h), need, top)
        # the row of cells just below the waterline
        waterline = bottom0 + draft_a - 0.25 * l0
        beam = l0 * sum(1 for y in cells if abs(y - waterline) < 0.5 * l0)
        mass = need * RHO
    below = y0 - bottom0   # the centre of mass above the bottom
    level = levels(os.path.join(rundir, "water.dump"), l0, x0)
    by_step = {int(r[0]): r for r in rows}
    drafts = [level[s] - (by_step[s][2] - below) for s in sorted(level)
              if s in by_step and s * dt >= 0.5 * t_end]
    if not drafts:
        return m
    m["draft_archimedes"] = draft_a
    m["draft"] = sum(drafts) / len(drafts)
    m["draft_rel_err"] = m["draft"] / draft_a - 1.0
    m["drift_l0"] = max(abs(r[1] - x0) for r in rows) / l0
    # heave: oscillation of the centre about its final mean, until the
    # waves it radiates return from the ends of the tank
    length = float(variables_.get("length", 0.3))
    t_back = 2.0 * (0.5 * length - 0.5 * D) / math.sqrt(G * DEPTH)
    late = [r[2] for r in rows if r[0] * dt >= 0.5 * t_end]
    mean = sum(late) / len(late)
    early = [r for r in rows if r[0] * dt <= t_back]
    ts = [r[0] * dt for r in early]
    up = crossings(ts, [r[2] - mean for r in early])
    m["heave_period"] = (up[-1] - up[0]) / (len(up) - 1) if len(up) >= 2 else None
    ref = None
    if shape == "disc" and abs(ratio - 0.5) < 1e-9 and beam > 0.0:
        added = RHO * math.pi * beam * beam / 8.0
        ref = 2.0 * math.pi * math.sqrt((mass + added) / (RHO * G * beam))
    m["heave_period_ref"] = ref
    m["heave_period_rel_err"] = (m["heave_period"] / ref - 1.0
                                 if ref and m["heave_period"] else None)
    rows = early
    peaks = []
    for a, b in zip(up, up[1:]):
        window = [r[2] for r, t in zip(rows, ts) if a <= t < b]
        if window:
            peaks.append(max(window) - min(window))
    m["heave_decay"] = (sum(q / p for p, q in zip(peaks, peaks[1:])) / (len(peaks) - 1)
                        if len(peaks) >= 2 and all(p > 0 for p in peaks) else None)
    return m


def accept(m, quick):
    # the acceptance: the draft within 2 % of the Archimedes draft and
    # a drift under 0.5 l0 (quick: 1 l0 over 2 s); resting, the contact within
    # 2 % of the weight in water
    if m.get("contact_rel_err") is not None:
        return abs(m["contact_rel_err"]) <= 0.02
    if m.get("draft_rel_err") is None:
        return False
    return abs(m["draft_rel_err"]) <= 0.02 and m["drift_l0"] < (1.0 if quick else 0.5)


CASES = {"floating": ("in.floating", variables, metrics, accept)}
CHECKS = {"floating": check}
