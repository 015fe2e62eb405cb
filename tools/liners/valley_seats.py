#!/usr/bin/env python3
"""Where a ball seats in a liner profile's valleys, how steep the flanks it touches are, and
whether it locks there by friction (docs/liners.md#ball-locking-valleys).

Usage: /usr/bin/python3 tools/liners/valley_seats.py LINER PLATE_DEG BALL_RADIUS_M [MU [MARGIN_DEG]]

LINER is a profile file (angle_deg,radius_m; docs/liners.md#profile-files) or a binary STL of a
built liner (`millsim mesh SCENARIO -o liner.stl`: the mesh a scene meshes, whose vertices a
discretisation places, with steeper or gentler chords than the profile's), read at its lowest y.

As a module: seats(angles_deg, radii_m, plate_deg, ball_radius) -> [Seat], and
locking_seats(seats, mu, margin_deg) -> the seats that lock.

The profile (angle_deg, radius_m: one plate, copied to both neighbours) is taken as the polyline
millsim meshes between its points. A ball's centre on the ray at angle a can go out to c(a), the
largest distance from the axis at which the ball still clears every segment (in closed form:
where the ray first enters a segment's capsule, the discs round its ends and the strip along it). The seats are the local maxima of c(a): found on a 0.01 degree
sweep, then refined by golden-section search to 1e-9 rad. At a seat the ball touches the profile
on one side of its centre's radial or on both (a wedge); on each side the contact is the nearest
point of the profile to the centre. A flank's angle off the radial is 90 degrees less the angle
between the contact normal (contact to centre) and the inward radial at the centre: 0 for a wall
along the radial, 90 for a floor across it.

Two verdicts. A wedge of flanks theta1 and theta2 off the radial holds a ball by friction alone
(the two contact forces equal, opposite and along the chord between the contacts, which makes
the angle (theta1 + theta2) / 2 with both normals) when tan((theta1 + theta2) / 2) < mu:
wedge_locks(). The lab liner's rule (docs/liners.md#ball-locking-valleys) is stricter and
judges flank by flank: a two-sided seat fails at mu with a margin when a flank it touches stands
less than atan(mu) + margin off the radial: locking_seats(). Needs python3-numpy
(tools/install-deps.sh)."""
import csv
import dataclasses
import math
import sys

import numpy as np

SWEEP_STEP_DEG = 0.01    # the seat search's sweep of centre angles
SWEEP_CHUNK_DEG = 1.0    # the sweep's rays in chunks, each against the segments near it (speed)
CONTACT_TOLERANCE = 1e-7  # m: a side whose nearest point is farther than radius + this is not touched
SAME_SEAT_DEG = 1e-5     # two refined seats closer than this are one (a valley on the plate boundary)
GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclasses.dataclass
class Flank:
    side: str                 # "before" (smaller angle than the centre's) or "after"
    contact_deg: float        # the contact point's angle
    off_radial_deg: float     # the flank's angle off the radial through the ball's centre


@dataclasses.dataclass
class Seat:
    angle_deg: float          # the ball centre's angle
    centre_radius: float      # its distance from the axis (m)
    flanks: list              # the touched flanks: one (a floor) or two (a wedge)

    @property
    def wedged(self):
        return len(self.flanks) == 2

    def steepest_deg(self):
        return min(f.off_radial_deg for f in self.flanks)


def read_profile(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return [float(r["angle_deg"]) for r in rows], [float(r["radius_m"]) for r in rows]


def read_stl_section(path, plate_deg):
    """One plate of a binary STL liner's cross-section at its lowest y: the vertices there as
    (angle_deg, radius) from the first vertex at or after angle 0, with millsim's liner angle
    (x = r cos, z = r sin: angle = atan2(z, x), rising along the liner's motion; plate 0 starts
    at 0 in a liner `millsim mesh` writes). The mesh is periodic, so the window of one plate
    from any vertex closes on a vertex (float32 vertices: angles to about 1e-6 degree)."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 84:
        raise SystemExit(f"{path}: not a binary STL (shorter than its header)")
    count = int(np.frombuffer(data[80:84], dtype="<u4")[0])
    if len(data) != 84 + 50 * count:
        raise SystemExit(f"{path}: not a binary STL ({len(data)} bytes for {count} facets; "
                         "`millsim mesh SCENARIO -o liner.stl` writes one)")
    record = np.dtype([("normal", "<f4", 3), ("vertices", "<f4", (3, 3)), ("attribute", "<u2")])
    vertices = np.frombuffer(data[84:], dtype=record)["vertices"].reshape(-1, 3).astype(float)
    section = vertices[np.abs(vertices[:, 1] - vertices[:, 1].min()) < 1e-6]
    angles = np.round(np.degrees(np.arctan2(section[:, 2], section[:, 0])), 7) % 360.0
    radii = np.hypot(section[:, 0], section[:, 2])
    unique = sorted({(round(a, 7), r) for a, r in zip(angles, radii)})
    merged = []
    for a, r in unique:  # the same vertex from several facets
        if not merged or a - merged[-1][0] > 1e-6:
            merged.append((a, r))
    start = merged[0][0]
    window = [(a - start, r) for a, r in merged if a - start <= plate_deg + 1e-4]
    if abs(window[-1][0] - plate_deg) > 1e-4:
        raise SystemExit(f"{path}: no vertex one plate ({plate_deg} deg) after the first: is the plate angle right?")
    return [a for a, _ in window], [r for _, r in window]


def read_liner(path, plate_deg):
    """A profile file's points, or a binary STL liner's cross-section (by the file's extension)."""
    if path.lower().endswith(".stl"):
        return read_stl_section(path, plate_deg)
    return read_profile(path)


def check_plate(angles_deg, radii, plate_deg):
    """A profile that is not one whole plate would give seats of a liner that does not exist."""
    if len(angles_deg) < 2 or any(b <= a for a, b in zip(angles_deg[:-1], angles_deg[1:])):
        raise ValueError("the profile's angles must rise")
    span = angles_deg[-1] - angles_deg[0]
    if abs(span - plate_deg) > 1e-4:
        raise ValueError(f"the profile spans {span:g} deg, not the plate's {plate_deg:g} deg")
    if abs(radii[-1] - radii[0]) > 1e-6:  # float32 STL vertices hold about 3e-8 m
        raise ValueError(f"the profile ends at radius {radii[-1]:.9g} m, not at the {radii[0]:.9g} m it starts "
                         "with: plates would not join")


def periodic_segments(angles_deg, radii, plate_deg):
    """The profile's segments over three plates (the plate and both neighbours) in the plane:
    x = r sin(angle), z = r cos(angle) (the tool's own frame: only angles relative to each other
    matter); returns the segments' start and end points (n x 2)."""
    check_plate(angles_deg, radii, plate_deg)
    angles = np.radians(np.asarray(angles_deg, dtype=float))
    r = np.asarray(radii, dtype=float)
    span = math.radians(plate_deg)
    a = np.concatenate([angles - span, angles, angles + span])
    rr = np.concatenate([r, r, r])
    points = np.column_stack([rr * np.sin(a), rr * np.cos(a)])
    keep = np.any(np.abs(np.diff(points, axis=0)) > 0.0, axis=1)  # a plate's last point is the next one's first
    return points[:-1][keep], points[1:][keep]


def nearest_points(centres, starts, ends):
    """The nearest point of every segment to every centre: (n_centres x n_segments x 2)."""
    d = ends - starts
    t = np.einsum("csk,sk->cs", centres[:, None, :] - starts[None, :, :], d) / np.einsum("sk,sk->s", d, d)
    t = np.clip(t, 0.0, 1.0)
    return starts[None, :, :] + t[..., None] * d[None, :, :]


def slab_interval(s_rate, offset, low, high):
    """Where the ray point s u lies in the slab low <= s s_rate - offset <= high: the interval of s
    (n_rays x n_segments); the whole line, or nothing, where the ray runs along the slab."""
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = (offset + low) / s_rate, (offset + high) / s_rate
    along = s_rate == 0.0
    inside = (-offset >= low) & (-offset <= high)
    enter = np.where(along, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
    leave = np.where(along, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
    return enter, leave


def disc_entry(u, points, ball_radius):
    """Where the ray from the axis along each u first reaches ball_radius of each point, inf where
    it never does: the smaller root of |s u - p|^2 = r^2."""
    b = u @ points.T
    disc = b * b - np.sum(points * points, axis=1)[None, :] + ball_radius * ball_radius
    with np.errstate(invalid="ignore"):
        return np.where(disc >= 0.0, b - np.sqrt(np.maximum(disc, 0.0)), np.inf)


def outermost_centres(angles_rad, starts, ends, ball_radius):
    """c(a) for each angle: the farthest centre from the axis that clears the profile, where the
    ray from the axis first enters a segment's capsule (the points within the ball's radius of
    the segment: the discs round its ends and the strip along it), in closed form."""
    angles_rad = np.atleast_1d(angles_rad)
    u = np.column_stack([np.sin(angles_rad), np.cos(angles_rad)])
    d = ends - starts
    length = np.hypot(d[:, 0], d[:, 1])
    along = d / length[:, None]
    across = np.column_stack([-along[:, 1], along[:, 0]])
    a_enter, a_leave = slab_interval(u @ along.T, np.sum(starts * along, axis=1)[None, :], 0.0, length[None, :])
    n_enter, n_leave = slab_interval(u @ across.T, np.sum(starts * across, axis=1)[None, :], -ball_radius, ball_radius)
    enter, leave = np.maximum(a_enter, n_enter), np.minimum(a_leave, n_leave)
    strip = np.where(enter <= leave, enter, np.inf)
    first = np.minimum(strip, np.minimum(disc_entry(u, starts, ball_radius), disc_entry(u, ends, ball_radius)))
    first = np.where(first > 0.0, first, np.inf)  # the axis is clear: a capsule behind it does not count
    return np.min(first, axis=1)


def swept_centres(sweep, starts, ends, ball_radius):
    """c(a) over the sweep, a chunk of rays at a time against the segments that can touch a ball
    on them (those reaching within two ball diameters of the chunk's angles)."""
    a_start, a_end = np.arctan2(starts[:, 0], starts[:, 1]), np.arctan2(ends[:, 0], ends[:, 1])
    low, high = np.minimum(a_start, a_end), np.maximum(a_start, a_end)
    inner = np.hypot(starts[:, 0], starts[:, 1]).min() - 2.0 * ball_radius
    margin = 4.0 * ball_radius / max(inner, ball_radius)
    per_chunk = max(1, int(round(SWEEP_CHUNK_DEG / SWEEP_STEP_DEG)))
    c = np.empty(len(sweep))
    for first in range(0, len(sweep), per_chunk):
        rays = sweep[first:first + per_chunk]
        near = (high >= rays[0] - margin) & (low <= rays[-1] + margin)
        c[first:first + len(rays)] = outermost_centres(rays, starts[near], ends[near], ball_radius)
    return c


def refine_seat(a_low, a_high, starts, ends, ball_radius):
    """The angle of c's maximum in [a_low, a_high] by golden-section search (c is unimodal there)."""
    c = lambda a: outermost_centres(a, starts, ends, ball_radius)[0]
    x1, x2 = a_high - GOLDEN * (a_high - a_low), a_low + GOLDEN * (a_high - a_low)
    f1, f2 = c(x1), c(x2)
    while a_high - a_low > 1e-9:
        if f1 < f2:
            a_low, x1, f1 = x1, x2, f2
            x2 = a_low + GOLDEN * (a_high - a_low)
            f2 = c(x2)
        else:
            a_high, x2, f2 = x2, x1, f1
            x1 = a_high - GOLDEN * (a_high - a_low)
            f1 = c(x1)
    best = 0.5 * (a_low + a_high)
    return best, c(best)


def touched_flanks(angle, centre_radius, starts, ends, ball_radius):
    """The nearest contact on each side of the centre's radial, if the ball touches that side (one
    contact when both sides' nearest points are the same point: a vertex or a floor under the
    centre)."""
    centre = centre_radius * np.array([math.sin(angle), math.cos(angle)])
    points = nearest_points(centre[None, :], starts, ends)[0]
    distances = np.linalg.norm(points - centre, axis=1)
    radial = centre / centre_radius
    side = points[:, 0] * radial[1] - points[:, 1] * radial[0]  # >= 0: at the centre's angle or larger
    contacts = []
    for name, on_side in (("before", side < 0.0), ("after", side >= 0.0)):
        if not np.any(on_side):
            continue
        k = np.flatnonzero(on_side)[np.argmin(distances[on_side])]
        if distances[k] <= ball_radius + CONTACT_TOLERANCE:
            contacts.append((name, points[k], distances[k]))
    if len(contacts) == 2 and np.linalg.norm(contacts[0][1] - contacts[1][1]) < 1e-6:
        contacts = [contacts[0] if contacts[0][2] <= contacts[1][2] else contacts[1]]
    flanks = []
    for name, point, distance in contacts:
        normal = (centre - point) / distance
        to_normal = math.degrees(math.acos(max(-1.0, min(1.0, float(-normal @ radial)))))
        flanks.append(Flank(name, math.degrees(math.atan2(point[0], point[1])), 90.0 - to_normal))
    return flanks


def seats(angles_deg, radii, plate_deg, ball_radius):
    """The seats of one plate's valleys for a ball of the given radius, in angle order."""
    starts, ends = periodic_segments(angles_deg, radii, plate_deg)
    sweep = np.radians(np.arange(-1.0, plate_deg + 1.0 + SWEEP_STEP_DEG / 2, SWEEP_STEP_DEG))
    c = swept_centres(sweep, starts, ends, ball_radius)
    found = []
    for k in range(1, len(sweep) - 1):
        if not (c[k] >= c[k - 1] and c[k] > c[k + 1]):
            continue
        angle, centre = refine_seat(sweep[k - 1], sweep[k + 1], starts, ends, ball_radius)
        # a valley on the plate boundary is found near 0 and near plate_deg: keep it once
        wrapped = math.degrees(angle) % plate_deg
        if any(min(abs(wrapped - s.angle_deg), plate_deg - abs(wrapped - s.angle_deg)) < SAME_SEAT_DEG for s in found):
            continue
        flanks = touched_flanks(angle, centre, starts, ends, ball_radius)
        for f in flanks:  # the contacts turn with the seat into its plate
            f.contact_deg += wrapped - math.degrees(angle)
        found.append(Seat(wrapped, centre, flanks))
    return sorted(found, key=lambda s: s.angle_deg)


def lock_limit_deg(mu, margin_deg):
    """The least angle off the radial at which a wedge's flank does not lock at mu with the margin."""
    return math.degrees(math.atan(mu)) + margin_deg


def locking_seats(found, mu, margin_deg=0.0):
    """The rule's verdict: the two-sided seats with a touched flank steeper than the lock limit."""
    limit = lock_limit_deg(mu, margin_deg)
    return [s for s in found if s.wedged and s.steepest_deg() < limit]


def wedge_locks(seat, mu):
    """The wedge's own verdict: friction alone holds the ball (the mean flank angle within the
    friction angle)."""
    if not seat.wedged:
        return False
    mean = 0.5 * (seat.flanks[0].off_radial_deg + seat.flanks[1].off_radial_deg)
    return math.tan(math.radians(mean)) < mu


def describe(seat, mu, margin_deg=0.0):
    flanks = ", ".join(f"{f.side} flank {f.off_radial_deg:.1f} deg off the radial (contact at {f.contact_deg:.2f} deg)"
                       for f in seat.flanks)
    if wedge_locks(seat, mu):
        verdict = f"self-locking at mu = {mu:g}"
    elif locking_seats([seat], mu, margin_deg):
        verdict = f"not self-locking, but a flank within atan(mu) + {margin_deg:g} deg (fails the rule)"
    else:
        verdict = "not locking (passes the rule)"
    return (f"seat at {seat.angle_deg:.2f} deg, centre {seat.centre_radius:.5f} m from the axis, "
            f"{'a wedge' if seat.wedged else 'one contact'}: {flanks}: {verdict}")


def main():
    if len(sys.argv) < 4:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    path, plate, radius = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    mu = float(sys.argv[4]) if len(sys.argv) > 4 else 0.75
    margin = float(sys.argv[5]) if len(sys.argv) > 5 else 0.0
    try:
        angles, radii = read_liner(path, plate)
        found = seats(angles, radii, plate, radius)
    except (OSError, KeyError, ValueError) as e:
        print(f"valley_seats: {path}: {e}", file=sys.stderr)
        return 2
    print(f"{path}: ball radius {radius} m, mu = {mu}: a wedge locks below "
          f"{lock_limit_deg(mu, margin):.1f} deg off the radial (friction angle "
          f"{math.degrees(math.atan(mu)):.1f} deg + margin {margin:g} deg)")
    for seat in found:
        print("  " + describe(seat, mu, margin))
    return 0


if __name__ == "__main__":
    sys.exit(main())
