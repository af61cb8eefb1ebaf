// The box [-1, 1]^3 minus a ball of radius 0.5: region 1, the box faces marked 2,
// the spherical hole 5; for tests/tet_formats.rs.
SetFactory("OpenCASCADE");
Box(1) = {-1, -1, -1, 2, 2, 2};
Sphere(2) = {0, 0, 0, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Physical Volume(1) = {3};
Physical Surface(2) = {1, 2, 3, 4, 5, 6};
Physical Surface(5) = {7};
Mesh.MeshSizeMax = 0.5;
