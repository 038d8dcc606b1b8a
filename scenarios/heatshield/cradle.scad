// The heatshield's cradle: a block 40 x 110 x 18 mm (top face z = 8) with a cylindrical groove
// of radius 15.3 mm along y whose axis is at z = 15: the shield's curved bottom rests in it.
$fn = 128;
difference() {
  translate([-20, -55, -10]) cube([40, 110, 18]);
  translate([0, -60, 15]) rotate([-90, 0, 0]) cylinder(r = 15.3, h = 120);
}
