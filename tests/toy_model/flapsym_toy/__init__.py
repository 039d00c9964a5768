"""A single-wing toy flapping model: one wing at the centre of mass, its stroke phi = A sin(omega t), its
lift k (R phidot)^2 along z_b acting at the wing's centre of pressure, R sin(phi) along y_b."""
