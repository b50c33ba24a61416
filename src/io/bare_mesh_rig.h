// src/io/bare_mesh_rig.h — internal: what a bare mesh file is lit and painted with when it is rendered
// without a scene file (`phong render bunny.obj`; sceneForMeshFile, include/phong/scene_io.h): the classic
// three-point light rig around its bounding box, and a grey plastic for meshes the file gives no material.
// The camera is the renderer's automatic framing (resolveCamera, include/phong/render.h).
#pragma once

#include <vector>

#include "phong/scene.h"

namespace phong::io {

// Key, fill and back (rim) point lights, without attenuation, placed for the automatic camera (on +Z,
// looking at the centre of the parts' bounding box) at distances that scale with the box.
std::vector<Light> threePointRig(const std::vector<MeshPart>& parts);

// The material named "grey-plastic": Ma 0.2, Md 0.7, Ms 0.35, Msh 32.
Material greyPlastic();

}  // namespace phong::io
