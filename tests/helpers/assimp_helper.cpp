// The Assimp helper program of tests/unit/test_mesh_loader.cpp (setAssimpHelper): what a client that
// cannot fork runs as its importer, reduced to the one call.
#include "phong/mesh_io.h"

int main(int argc, char** argv) { return argc == 2 ? phong::runAssimpHelper(argv[1]) : 2; }
