// tests/fuzz/loader_bench.cpp — times phong's own mesh readers (loadMeshFile) against Assimp 5.2.5 on the
// same files, to justify (tests/fuzz/README.md) reading OBJ, PLY and STL ourselves. Not part of ctest:
//   build-io/tests/phong_loader_bench FILE...
// Assimp is run with the post-processing loadMeshFile used to ask of it (triangulate, join identical
// vertices, sort by primitive type, validate), best of 3 runs each.
#include <chrono>
#include <cstdio>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "phong/error.h"
#include "phong/mesh_io.h"

int main(int argc, char** argv) {
  for (int a = 1; a < argc; ++a) {
    const std::string path = argv[a];
    double ours = 1e30, theirs = 1e30;
    std::size_t ourTris = 0, theirTris = 0;
    for (int run = 0; run < 3; ++run) {
      auto t0 = std::chrono::steady_clock::now();
      try {
        const phong::MeshFile f = phong::loadMeshFile(path);
        ourTris = f.stats.trianglesLoaded + f.stats.degenerateDropped;
      } catch (const phong::Error& e) {
        std::printf("phong: %s\n", e.what());
      }
      auto t1 = std::chrono::steady_clock::now();
      ours = std::min(ours, std::chrono::duration<double, std::milli>(t1 - t0).count());
      Assimp::Importer importer;
      t0 = std::chrono::steady_clock::now();
      const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_SortByPType | aiProcess_ValidateDataStructure);
      t1 = std::chrono::steady_clock::now();
      theirs = std::min(theirs, std::chrono::duration<double, std::milli>(t1 - t0).count());
      theirTris = 0;
      if (s)
        for (unsigned m = 0; m < s->mNumMeshes; ++m)
          for (unsigned f = 0; f < s->mMeshes[m]->mNumFaces; ++f) theirTris += s->mMeshes[m]->mFaces[f].mNumIndices == 3;
    }
    std::printf("%-40s phong %8.1f ms %8zu triangles | Assimp %8.1f ms %8zu triangles\n",
                path.substr(path.rfind('/') + 1).c_str(), ours, ourTris, theirs, theirTris);
  }
  return 0;
}
