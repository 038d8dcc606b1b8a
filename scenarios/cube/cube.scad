// 30 mm test cube, origin at the centre of its bottom face.
translate([-15, -15, 0]) cube([30, 30, 30]);
