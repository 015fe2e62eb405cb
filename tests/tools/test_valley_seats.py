#!/usr/bin/env python3
"""tools/liners/valley_seats.py on V valleys of known flank angles: the seat, the flanks' angles
off the radial to 0.1 degree, and the locking verdict at mu with a margin. The expected values
come from the V's construction (the ball's centre on the bisector at radius / sin(half opening)
from the apex, the angle between each straight flank and the line from that centre to the axis),
not from the tool's own search."""
import math
import os
import struct
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "liners"))
import valley_seats  # noqa: E402

APEX_RADIUS = 0.40   # m: the V's apex (towards the shell)
HUMP_RADIUS = 0.37   # m: where the flanks end and meet the neighbouring plates' flanks
BALL = 0.0075        # m: the lab mill's ball radius


def unit(v):
    n = math.hypot(*v)
    return (v[0] / n, v[1] / n)


def flank_direction(off_radial_deg, side):
    """A flank's direction from the apex (on the +z axis): inward, off the radial by the angle,
    towards smaller angles (side -1: x < 0) or larger ones (side +1)."""
    t = math.radians(off_radial_deg)
    return (side * math.sin(t), -math.cos(t))


def to_hump(direction):
    """The point where a flank from the apex reaches the hump radius."""
    # |apex + s d| = HUMP_RADIUS with apex = (0, APEX_RADIUS)
    b = 2.0 * APEX_RADIUS * direction[1]
    c = APEX_RADIUS ** 2 - HUMP_RADIUS ** 2
    s = (-b - math.sqrt(b * b - 4.0 * c)) / 2.0
    return (s * direction[0], APEX_RADIUS + s * direction[1])


def v_plate(before_deg, after_deg):
    """One plate of straight flanks: the profile (angle from the plate's start, radius), the plate's
    span and the apex's angle in it."""
    start, end = to_hump(flank_direction(before_deg, -1)), to_hump(flank_direction(after_deg, +1))
    a_start, a_end = math.degrees(math.atan2(start[0], start[1])), math.degrees(math.atan2(end[0], end[1]))
    angles = [0.0, -a_start, a_end - a_start]
    radii = [HUMP_RADIUS, APEX_RADIUS, HUMP_RADIUS]
    return angles, radii, a_end - a_start, -a_start


def expected_seat(before_deg, after_deg):
    """The ball's centre (apex at angle 0) and each flank's angle off the radial through it."""
    d1, d2 = flank_direction(before_deg, -1), flank_direction(after_deg, +1)
    bisector = unit((d1[0] + d2[0], d1[1] + d2[1]))
    half_opening = 0.5 * math.acos(d1[0] * d2[0] + d1[1] * d2[1])
    s = BALL / math.sin(half_opening)
    centre = (s * bisector[0], APEX_RADIUS + s * bisector[1])
    radial = unit(centre)
    off = [math.degrees(math.acos(abs(d[0] * radial[0] + d[1] * radial[1]))) for d in (d1, d2)]
    return math.degrees(math.atan2(centre[0], centre[1])), math.hypot(*centre), off


class KnownV(unittest.TestCase):
    def check_v(self, before_deg, after_deg):
        angles, radii, span, apex = v_plate(before_deg, after_deg)
        found = valley_seats.seats(angles, radii, span, BALL)
        self.assertEqual(len(found), 1, found)
        seat = found[0]
        angle, centre, off = expected_seat(before_deg, after_deg)
        self.assertAlmostEqual(seat.angle_deg, apex + angle, delta=1e-4)
        self.assertAlmostEqual(seat.centre_radius, centre, delta=1e-8)
        self.assertTrue(seat.wedged)
        self.assertEqual([f.side for f in seat.flanks], ["before", "after"])
        for flank, expected in zip(seat.flanks, off):
            self.assertAlmostEqual(flank.off_radial_deg, expected, delta=0.05)
        return seat, off

    def test_symmetric_v(self):
        seat, off = self.check_v(20.0, 20.0)
        self.assertAlmostEqual(off[0], 20.0, delta=1e-9)  # the centre is on the apex's radial

    def test_asymmetric_v_reads_each_flank_at_its_contact(self):
        seat, off = self.check_v(30.0, 50.0)
        # the centre sits off the apex's radial, so the radial through it turns both angles
        self.assertGreater(abs(off[0] - 30.0), 0.1)

    def test_locking_at_mu_with_margin(self):
        limit = math.degrees(math.atan(0.75)) + 5.0  # 41.87 deg
        for flank_deg, locks_with_margin, locks_without in ((20.0, True, True), (40.0, True, False),
                                                           (45.0, False, False)):
            angles, radii, span, _ = v_plate(flank_deg, flank_deg)
            found = valley_seats.seats(angles, radii, span, BALL)
            self.assertEqual(bool(valley_seats.locking_seats(found, 0.75, 5.0)), locks_with_margin, flank_deg)
            self.assertEqual(bool(valley_seats.locking_seats(found, 0.75, 0.0)), locks_without, flank_deg)
        self.assertAlmostEqual(valley_seats.lock_limit_deg(0.75, 5.0), limit, delta=1e-12)

    def test_an_asymmetric_wedge_locks_by_its_mean_flank_angle(self):
        # flanks 30 and 50 deg: the mean, 40 deg, is outside the friction angle at mu = 0.75
        # (36.9 deg) and inside it at mu = 0.9 (42.0 deg); the rule fails the 30 deg flank at both
        angles, radii, span, _ = v_plate(30.0, 50.0)
        seat = valley_seats.seats(angles, radii, span, BALL)[0]
        self.assertFalse(valley_seats.wedge_locks(seat, 0.75))
        self.assertTrue(valley_seats.wedge_locks(seat, 0.9))
        self.assertTrue(valley_seats.locking_seats([seat], 0.75, 0.0))

    def test_a_binary_stl_liner_reads_as_its_profile(self):
        # two plates of the asymmetric V extruded along y as framework/app/src/scene/liner.cpp
        # lays a liner out (x = r cos, z = r sin of the profile's angle); its section gives the
        # profile's seats
        angles, radii, span, _ = v_plate(30.0, 50.0)
        ring = [(a + k * span, r) for k in range(2) for a, r in zip(angles, radii)]
        points = [(r * math.cos(math.radians(a)), r * math.sin(math.radians(a))) for a, r in ring]
        facets = []
        for (x0, z0), (x1, z1) in zip(points[:-1], points[1:]):
            if (x0, z0) == (x1, z1):
                continue
            facets.append([(x0, 0.0, z0), (x1, 0.0, z1), (x1, 0.1, z1)])
            facets.append([(x0, 0.0, z0), (x1, 0.1, z1), (x0, 0.1, z0)])
        with tempfile.TemporaryDirectory() as folder:
            path = os.path.join(folder, "liner.stl")
            with open(path, "wb") as f:
                f.write(b"\0" * 80 + struct.pack("<I", len(facets)))
                for facet in facets:
                    f.write(struct.pack("<3f", 0.0, 0.0, 0.0))
                    for v in facet:
                        f.write(struct.pack("<3f", *v))
                    f.write(struct.pack("<H", 0))
            section = valley_seats.read_liner(path, span)
        from_stl = valley_seats.seats(*section, span, BALL)
        from_profile = valley_seats.seats(angles, radii, span, BALL)
        self.assertEqual(len(from_stl), 1, from_stl)
        self.assertAlmostEqual(from_stl[0].angle_deg, from_profile[0].angle_deg, delta=1e-3)
        for a, b in zip(from_stl[0].flanks, from_profile[0].flanks):
            self.assertEqual(a.side, b.side)
            self.assertAlmostEqual(a.off_radial_deg, b.off_radial_deg, delta=1e-3)

    def test_a_symmetric_valley_on_the_plates_boundary_is_found_once(self):
        # found near 0 and near the plate's end: kept once, whatever the rounding, at any angle
        for flank_deg in (10.0, 13.0, 16.0, 20.0, 34.0, 37.0, 40.0, 55.0):
            angles, radii, span, apex = v_plate(flank_deg, flank_deg)
            shifted = [0.0, angles[2] - apex, span]
            found = valley_seats.seats(shifted, [APEX_RADIUS, HUMP_RADIUS, APEX_RADIUS], span, BALL)
            self.assertEqual(len(found), 1, (flank_deg, found))
            self.assertLess(min(found[0].angle_deg, span - found[0].angle_deg), 1e-4)
            if flank_deg >= 16.0:  # narrower, and the ball bridges the V on the humps' tips
                self.assertEqual(bool(valley_seats.locking_seats(found, 0.75, 5.0)), flank_deg < 41.87, flank_deg)

    def test_a_profile_that_is_not_one_plate_is_refused(self):
        angles, radii, span, _ = v_plate(30.0, 30.0)
        with self.assertRaisesRegex(ValueError, "spans"):
            valley_seats.seats(angles, radii, 2.0 * span, BALL)
        with self.assertRaisesRegex(ValueError, "plates would not join"):
            valley_seats.seats(angles, radii[:-1] + [radii[-1] + 1e-3], span, BALL)

    def test_a_valley_on_the_plates_boundary_is_found_once(self):
        # the same asymmetric V cut at its apex: the plate runs apex, hump, apex, so the valley
        # straddles the boundary between one plate and the next
        angles, radii, span, apex = v_plate(30.0, 50.0)
        shifted = [0.0, angles[2] - apex, span]
        found = valley_seats.seats(shifted, [APEX_RADIUS, HUMP_RADIUS, APEX_RADIUS], span, BALL)
        self.assertEqual(len(found), 1, found)
        angle, centre, off = expected_seat(30.0, 50.0)
        self.assertAlmostEqual(found[0].angle_deg, angle % span, delta=1e-4)
        self.assertAlmostEqual(found[0].centre_radius, centre, delta=1e-8)
        for flank, expected in zip(found[0].flanks, off):
            self.assertAlmostEqual(flank.off_radial_deg, expected, delta=0.05)


if __name__ == "__main__":
    unittest.main()
