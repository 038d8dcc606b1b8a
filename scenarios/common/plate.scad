// A flat fixture plate, 80 x 80 x 10 mm, top face at z = 0.
translate([-40, -40, -10]) cube([80, 80, 10]);
