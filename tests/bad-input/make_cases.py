#!/usr/bin/env python3
"""tests/bad-input/make_cases.py — writes the bad-input catalogue: one small malformed scene or mesh per
case under cases/, and cases.txt, the manifest tests/unit/test_bad_input.cpp reads (one case a line:
FILE <tab> EXIT CODE <tab> a substring the one-line error must contain). Every file is written here, by
hand or by a few lines of code; nothing is copied from ../shared. Run it again after adding a case:
    python3 tests/bad-input/make_cases.py
"""
import os, struct

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "cases")
os.makedirs(os.path.join(OUT, "meshes"), exist_ok=True)
cases = []

def case(name, content, message, code=1):
    path = os.path.join(OUT, name)
    with open(path, "wb") as f:
        f.write(content.encode() if isinstance(content, str) else content)
    cases.append((name, code, message))

def helper(name, content):  # a file a case refers to, not a case itself
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(content.encode() if isinstance(content, str) else content)

TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
PLY_HEAD = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"

# ---- scenes ------------------------------------------------------------------------------------------------
case("scene_empty.json", "", "empty file")
case("scene_syntax.json", '{\n  "image": {"width": 64,,}\n}', ":2:")
case("scene_trailing_garbage.json", '{"image": {}} x', ":1:")
case("scene_top_array.json", "[1, 2, 3]", "a JSON object at the top level")
case("scene_unknown_key.json", '{"camera": {"fov": 45}}', "camera.fov: unknown key (did you mean 'fovy'?)")
case("scene_wrong_type.json", '{"image": {"width": "wide"}}', "image.width: expected a number, got a string")
case("scene_width_zero.json", '{"image": {"width": 0}}', "image.width: width must be 1 to 16384 pixels")
case("scene_width_huge.json", '{"image": {"width": 16385}}', "width must be 1 to 16384 pixels, got 16385")
case("scene_height_billions.json", '{"image": {"height": 4000000000}}', "image.height: integer out of range")
case("scene_size_fraction.json", '{"image": {"height": 480.5}}', "must be an integer")
case("scene_fovy_180.json", '{"camera": {"fovy": 180}}', "camera.fovy: must be between 0 and 180")
case("scene_near_far.json", '{"camera": {"near": 10, "far": 5}}', "must be less than far")
case("scene_camera_coincide.json", '{"camera": {"position": [1, 2, 3], "target": [1, 2, 3]}}', "coincide")
case("scene_camera_up_parallel.json", '{"camera": {"position": [0, 5, 0], "up": [0, 1, 0]}}', "parallel to the view direction")
case("scene_vector_length.json", '{"camera": {"position": [0, 5]}}', "expected an array of 3 numbers, got 2 elements")
case("scene_attenuation_zero.json", '{"lights": [{"constantAttenuation": 0}]}', "all zero")
case("scene_attenuation_negative.json", '{"lights": [{"linearAttenuation": -1}]}', "lights[0].linearAttenuation: must not be negative")
case("scene_spot_cutoff.json", '{"lights": [{"type": "spot", "spotCutoff": 91}]}', "lights[0].spotCutoff")
case("scene_spot_exponent.json", '{"lights": [{"type": "spot", "spotExponent": 129}]}', "lights[0].spotExponent")
case("scene_directional_position.json", '{"lights": [{"type": "directional", "position": [0, 0, 0]}]}', "does not apply to a directional light")
case("scene_light_type.json", '{"lights": [{"type": "laser"}]}', "unknown light type 'laser'")
case("scene_unknown_material.json", '{"objects": [{"mesh": {"primitive": "cube"}, "material": "gold"}]}', "objects[0].material: unknown material 'gold'")
case("scene_duplicate_key.json", '{"image": {"width": 10, "width": 20}}', "image.width: duplicate key")
case("scene_deep.json", "[" * 65 + "]" * 65, "nested deeper than 64 levels")
case("scene_deep_object.json", '{"a":' * 200 + "1" + "}" * 200, "nested deeper than 64 levels")
case("scene_number_overflow.json", '{"image": {"width": 1e999}}', "number overflow")
case("scene_nan_literal.json", '{"globalAmbient": [NaN, 0, 0]}', ":1:")
case("scene_version.json", '{"version": 2}', "unsupported version 2")
case("scene_segments.json", '{"objects": [{"mesh": {"primitive": "sphere", "segments": 2}}]}', "segments: must be at least 3")
case("scene_too_finely_divided.json", '{"objects": [{"mesh": {"primitive": "sphere", "segments": 100000, "rings": 1000}}]}', "too finely divided")
case("scene_plane_billions.json", '{"objects": [{"mesh": {"primitive": "plane", "subdivisions": 2000000000}}]}', "too finely divided")
case("scene_primitives_total.json", '{"objects": [' + ", ".join(
    '{"mesh": {"primitive": "torus", "segments": 4000, "rings": %d}}' % r for r in (4000, 3999, 3998)) + "]}",
    "the scene's primitives together exceed")
case("scene_scale_zero.json", '{"objects": [{"mesh": {"primitive": "cube"}, "transform": {"scale": [1, 0, 1]}}]}', "must not be zero")
case("scene_missing_mesh.json", '{"objects": [{"mesh": "meshes/no_such_file.obj"}]}', "objects[0].mesh: mesh file not found")
case("scene_empty_mesh_path.json", '{"objects": [{"mesh": ""}]}', "the mesh path is empty")
case("scene_object_without_mesh.json", '{"objects": [{"material": "x"}]}', 'needs a "mesh"')
case("scene_invalid_utf8.json", b'{"objects": [{"mesh": "\xff\xfe.obj"}]}', ":1:")
case("scene_binary.json", bytes(range(256)), ":1:")
helper("meshes/bad_index.obj", TRI + "f 1 2 9\n")
case("scene_bad_mesh.json", '{"objects": [{"mesh": "meshes/bad_index.obj"}]}', "bad_index.obj:4: vertex index 9 out of range")
case("scene_mesh_is_directory.json", '{"objects": [{"mesh": "meshes"}]}',
     'objects[0].mesh: "meshes" is a directory, not a mesh file')

# ---- OBJ ---------------------------------------------------------------------------------------------------
case("obj_empty.obj", "", "empty file")
case("obj_no_faces.obj", TRI, "no triangles")
case("obj_text.obj", "this is not a mesh file\nat all\n", "no triangles")
case("obj_index_zero.obj", TRI + "f 0 1 2\n", ":4: vertex index 0 is invalid (OBJ indices start at 1)")
case("obj_index_out_of_range.obj", TRI + "f 1 2 4\n", ":4: vertex index 4 out of range (3 vertices so far)")
case("obj_index_huge.obj", TRI + "f 1 2 99999999999999999999\n", ":4: bad vertex index")
case("obj_relative_no_vertices.obj", "f -3 -2 -1\n", ":1: vertex index -3 out of range (0 vertices so far)")
case("obj_forward_reference.obj", "v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n", ":2: vertex index 2 out of range")
case("obj_normal_out_of_range.obj", TRI + "vn 0 0 1\nf 1//1 2//1 3//2\n", ":5: normal index 2 out of range (1 normal so far)")
case("obj_bad_corner.obj", TRI + "f 1 2 three\n", ":4: bad vertex index 'three'")
case("obj_bad_number.obj", "v 0 0 0\nv 1 zero 0\n", ":2: expected a number in v, got 'zero'")
case("obj_short_vertex.obj", "v 0 0\n", ":1: v needs 3 numbers")
case("obj_utf16.obj", "\ufeffv 0 0 0\n".encode("utf-16-be"), "UTF-16 text is not supported")
case("obj_all_degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n", "no triangles")
case("obj_all_nan.obj", "v nan 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "no triangles")
case("obj_points_lines.obj", TRI + "p 1 2 3\nl 1 2 3\nf 1 2\n", "no triangles")
helper("obj_bad_mtl.mtl", "newmtl red\nKd 1 zero 0\n")
case("obj_bad_mtl.obj", "mtllib obj_bad_mtl.mtl\n" + TRI + "usemtl red\nf 1 2 3\n", "obj_bad_mtl.mtl:2: expected a number in Kd")
case("obj_gzip.obj.gz", b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\x03", "gzip-compressed mesh files are not supported")

# ---- PLY ---------------------------------------------------------------------------------------------------
case("ply_not_ply.ply", "solid nope\n", ":1: not a PLY file")
case("ply_no_end_header.ply", PLY_HEAD, "the header has no end_header line")
case("ply_truncated_header.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty flo", "bad property line")
case("ply_no_format.ply", "ply\nelement vertex 0\nend_header\n", "the header has no format line")
case("ply_bad_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format 'binary_middle_endian'")
case("ply_version.ply", "ply\nformat ascii 2.0\nend_header\n", "unsupported PLY version '2.0'")
case("ply_unknown_keyword.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n", ":3: unknown header keyword 'elemnt'")
case("ply_bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", ":4: bad property line")
case("ply_float_list_count.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n", ":4: bad property line")
case("ply_property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", ":3: a property before any element")
case("ply_element_twice.ply", "ply\nformat ascii 1.0\nelement vertex 0\nelement vertex 0\nend_header\n", ":4: element 'vertex' is declared twice")
case("ply_bad_count.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", ":3: bad element count '-3'")
case("ply_ascii_billions.ply", PLY_HEAD.replace("vertex 3", "vertex 2000000000") + "end_header\n0 0 0\n",
     ":3: element 'vertex' claims 2000000000 entries")
case("ply_binary_billions.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n".encode() + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0),
     ":7: element 'face' claims 4000000000 entries")
case("ply_binary_truncated.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n".encode()
     + struct.pack(">7f", 0, 0, 0, 1, 0, 0, 0), "claims 3 entries")
case("ply_list_too_long.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
     "element face 1\nproperty list uint int vertex_indices\nend_header\n".encode() + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
     + struct.pack("<I", 3000000000) + struct.pack("<3i", 0, 1, 2), "a list of 3000000000 items does not fit")
case("ply_no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nproperty float v\nend_header\n0 0\n", ":3: the vertex element has no x, y and z")
case("ply_face_no_indices.ply", PLY_HEAD + "element face 1\nproperty list uchar int corners\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "no vertex_indices list")
case("ply_index_out_of_range.ply", PLY_HEAD + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
     "face 0: vertex index 3 out of range (the file has 3 vertices)")
case("ply_negative_index.ply", PLY_HEAD + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
     ":13: vertex index -1 out of range (face 0)")
case("ply_ascii_bad_number.ply", PLY_HEAD + "end_header\n0 0 0\n1 x 0\n0 1 0\n", ":9: expected a number, got 'x' (vertex 1)")
case("ply_ascii_truncated.ply", PLY_HEAD + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
     "the data ends inside element 'face'")
case("ply_points_only.ply", PLY_HEAD + "end_header\n0 0 0\n1 0 0\n0 1 0\n", "no triangles")
case("ply_float_index.ply", PLY_HEAD + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", "expected an integer")

# ---- STL ---------------------------------------------------------------------------------------------------
def stl_binary(count, triangles):
    b = b"binary STL written by make_cases.py".ljust(80, b" ") + struct.pack("<I", count)
    for t in triangles:
        b += struct.pack("<12fH", 0, 0, 1, *t, 0)
    return b
case("stl_count_too_big.stl", stl_binary(1000000, [(0, 0, 0, 1, 0, 0, 0, 1, 0)]), "binary STL header claims 1000000 triangles")
case("stl_too_short.stl", b"\x00" * 40, "too short for a binary STL")
case("stl_all_degenerate.stl", stl_binary(1, [(0, 0, 0, 1, 0, 0, 2, 0, 0)]), "no triangles")
case("stl_no_endsolid.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n", "no endsolid")
case("stl_bad_number.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 one 0\n", ":5: expected a number, got 'one'")
case("stl_bad_keyword.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacett\n", ":8: expected 'endfacet'")
case("stl_empty_solid.stl", "solid x\nendsolid x\n", "no triangles")

# ---- glTF and the rest (Assimp, behind cheap checks and in a child process) -----------------------------
case("gltf_not_json.gltf", '{"asset": {"version": "2.0"}, ', "not a glTF file: not valid JSON")
case("glb_bad_length.glb", b"glTF" + struct.pack("<II", 2, 9999) + b"\x00" * 12, "the GLB header says 9999 bytes, the file has 24")
case("glb_version1.glb", b"glTF" + struct.pack("<II", 1, 20) + b"\x00" * 8, "GLB version 1")
case("off_billions.off", "OFF\n3535352358 6 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "the OFF header claims 3535352358 vertices")
case("unknown_format.xyz", b"\x01\x02\x03 not a mesh in any format \xff", "")

with open(os.path.join(HERE, "cases.txt"), "w") as f:
    f.write("# The bad-input catalogue (generated by make_cases.py): FILE<TAB>EXIT CODE<TAB>MESSAGE SUBSTRING\n")
    f.write("# FILE is under tests/bad-input/cases/. The message is one line, names FILE, and contains the substring.\n")
    for name, code, message in cases:
        f.write("%s\t%d\t%s\n" % (name, code, message))
print(len(cases), "cases")
