// A unit ball: one region (3), its sphere marked 7; for tests/tet_formats.rs.
SetFactory("OpenCASCADE");
Sphere(1) = {0, 0, 0, 1};
Physical Volume(3) = {1};
Physical Surface(7) = {1};
Mesh.MeshSizeMax = 0.4;
