// The bracket's fixture: a plate 80 x 80 x 10 mm whose top face is z = 0, with a 2 mm deep
// pocket that locates the bracket's base (36 x 31 mm, 0.5 mm clearance, bead side at x = 0 of the part).
difference() {
  translate([-40, -40, -10]) cube([80, 80, 10]);
  translate([-0.5 - 17.5, -0.5 - 15, -2]) cube([36, 31, 3]);
}
