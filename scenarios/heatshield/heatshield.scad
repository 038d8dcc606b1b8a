// The heatshield: a thin curved sheet part, 30 x 30 x 100 mm (x, y, z). Its profile (x-y) is a
// U with a semicircular bottom of outer radius 15 mm and straight flanges; 2 mm sheet; two
// half-disc stiffening ribs inside the curve at z = 25 and z = 75.
// Object frame: x across, y up the profile, z along the part; origin at a corner of its box.
$fn = 96;
t = 2;
module profile() {
  difference() {
    union() { translate([15, 15]) circle(r = 15); translate([0, 15]) square([30, 15]); }
    union() { translate([15, 15]) circle(r = 15 - t); translate([t, 15]) square([30 - 2 * t, 16]); }
  }
}
module rib() {  // a half disc filling the curve's bottom, 2 mm thick
  intersection() { translate([15, 15]) circle(r = 14.5); square([30, 9]); }
}
linear_extrude(100) profile();
for (z = [25, 75]) translate([0, 0, z - 1]) linear_extrude(2) rib();
