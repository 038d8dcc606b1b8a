// The bracket: a U-bent sheet part, 3 mm walls, 35 x 30 x 35 mm (x, y, z), with a vertical
// stiffening bead on the outside of the left wall and a mounting hole in its base.
// Object frame: x across the U, y along the bend, z up; origin at the outer bottom corner.
$fn = 48;
t = 3;          // sheet thickness
bead_w = 4;     // bead width at the wall
bead_h = 2;     // how far the bead stands proud of the wall
module profile() {  // the U in the x-z plane, wall from x = bead_h
  difference() {
    translate([bead_h, 0]) offset(r = 2) offset(delta = -2) square([35 - bead_h, 35]);
    translate([bead_h + t, t]) offset(r = 1) offset(delta = -1) square([35 - bead_h - 2 * t, 40]);
  }
}
difference() {
  union() {
    rotate([90, 0, 0]) translate([0, 0, -30]) linear_extrude(30) profile();
    // the bead: a trapezoid ridge along z on the outer face of the left wall, centred in y
    translate([0, 15, 0]) rotate([0, 0, 0])
      linear_extrude(35) polygon([[bead_h + 0.01, -bead_w / 2], [0, -bead_w / 2 + bead_h], [0, bead_w / 2 - bead_h],
                                  [bead_h + 0.01, bead_w / 2]]);
  }
  translate([35 / 2 + bead_h / 2, 15, -1]) cylinder(d = 8, h = t + 2);
}
