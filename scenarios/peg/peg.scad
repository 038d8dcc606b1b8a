// A cylindrical peg, 20 mm diameter, 40 mm tall, origin at the centre of its bottom face.
cylinder(d = 20, h = 40, $fn = 48);
