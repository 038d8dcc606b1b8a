# engines: one MODULE library per physics backend
