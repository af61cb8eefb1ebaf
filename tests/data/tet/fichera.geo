// Fichera corner: the unit cube minus the octant [0.5, 1]^3, region 4, no
// marked faces (gmsh then writes no triangles); for tests/tet_formats.rs.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
BooleanDifference(3) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
Physical Volume(4) = {3};
Mesh.MeshSizeMax = 0.25;
