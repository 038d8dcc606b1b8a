// PFO fingers for the bracket (paper Table 2). Finger frame: inner (contact) face at x = 0,
// body at x < 0, tip at z = 0, the finger extends to z = -length, centred in y. mm, degrees.
// finger = "left": the round finger that enters the bracket; "right": the block finger outside,
// with a V/trapezoid slot along its face that takes the bracket's bead.
finger = "left";
diameter = 10;   // round finger diameter [mm]
width = 10;      // block finger width across the closing axis [mm]
cutwidth = 5;    // slot width at the face [mm]
cutdepth = 5;    // maximum slot depth [mm]
cutangle = 45;   // slot side angle from the face plane [deg]
length = 50;     // finger length [mm] (fixed)
thickness = 10;  // block finger thickness along the closing axis [mm] (fixed)
chamfer = 1;     // predetermined tip chamfer [mm]
$fn = 64;

module round_finger() {
  // a cylinder along z whose side touches x = 0, with a chamfered (coned) tip
  translate([-diameter / 2, 0, 0]) {
    translate([0, 0, -length]) cylinder(d = diameter, h = length - chamfer);
    translate([0, 0, -chamfer]) cylinder(d1 = diameter, d2 = diameter - 2 * chamfer, h = chamfer);
  }
}
module block_finger() {
  slot_depth = min(cutdepth, cutwidth / 2 * tan(cutangle));
  bottom = max(0, cutwidth / 2 - slot_depth / tan(cutangle));
  difference() {
    hull() {
      translate([-thickness, -width / 2, -length]) cube([thickness, width, length - chamfer]);
      translate([-thickness, -width / 2 + chamfer, -chamfer]) cube([thickness - chamfer, width - 2 * chamfer, chamfer]);
    }
    // the slot runs the full length along z
    translate([0, 0, -length - 1]) linear_extrude(length + 2)
      polygon([[0.01, -cutwidth / 2], [-slot_depth, -bottom], [-slot_depth, bottom], [0.01, cutwidth / 2]]);
  }
}
if (finger == "left") round_finger(); else block_finger();
