// PFO fingers for the heatshield (paper Table 3); both fingers get the same cut-out.
// Finger frame: inner face at x = 0, body at x < 0, tip at z = 0, extends to z = -length,
// centred in y. mm, degrees.
// The cut-out is a tapered pocket in the inner face at the tip: a flat floor dist_x (along the
// finger, from the tip) by dist_y (across) at depth `height`, its corners filleted with
// `radius`; walls rise from the floor at `angle` (from the face normal) and are clipped to the
// pocket's rim, cutdepth (along) by cutwidth (across).
finger = "left";
angle = 20;      // pocket wall angle [deg]
width = 30;      // finger width across the closing axis [mm]
dist_x = 13;     // floor length along the finger [mm]
dist_y = 13;     // floor width across the finger [mm]
radius = 5;      // floor corner fillet [mm]
height = 5;      // pocket depth into the finger [mm]
cutdepth = 15;   // rim length along the finger (fixed) [mm]
cutwidth = 30;   // rim width across the finger (fixed) [mm]
thickness = 20;  // finger thickness (fixed) [mm]
length = 75;     // finger length (fixed) [mm]
$fn = 48;

module rounded_rect(lx, ly, r) {  // in the y-z plane of the face, lx along z, ly along y
  rr = max(0.01, min(r, lx / 2 - 0.01, ly / 2 - 0.01));
  offset(r = rr) offset(delta = -rr) square([ly, lx], center = true);
}
module pocket() {
  grow = height * tan(angle);
  fx = min(dist_x, cutdepth); fy = min(dist_y, cutwidth);
  rx = min(cutdepth, fx + 2 * grow); ry = min(cutwidth, fy + 2 * grow);
  intersection() {
    hull() {
      // floor at depth `height`, rim at the face (slightly outside, to cut cleanly)
      translate([-height, 0, 0]) rotate([0, 90, 0]) linear_extrude(0.01) rotate([0, 0, 90]) rounded_rect(fx, fy, radius);
      translate([0.01, 0, 0]) rotate([0, 90, 0]) linear_extrude(0.01) rotate([0, 0, 90]) rounded_rect(rx, ry, radius);
    }
    translate([-height - 1, -cutwidth / 2, -cutdepth]) cube([height + 2, cutwidth, cutdepth + 1]);
  }
}
difference() {
  translate([-thickness, -width / 2, -length]) cube([thickness, width, length]);
  // the pocket is centred on the tip edge, so the half beyond the tip opens the finger's end
  pocket();
}
