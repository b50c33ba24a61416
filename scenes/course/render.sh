#!/bin/sh
# Renders every course image (README.md lists them) into OUTDIR: `make course` runs it, and so does the
# unit test CourseScenes.RenderScriptRendersEveryImage (with small images), so the scenes never rot.
#
# usage: scenes/course/render.sh PHONG OUTDIR [OPTION...]
#   PHONG   the phong program (e.g. build/phong)
#   OPTION  appended to every command, e.g. --width 64 --height 48 for a quick check
set -eu
if [ $# -lt 2 ]; then
  echo "usage: $0 PHONG OUTDIR [OPTION...]" >&2
  exit 2
fi
phong=$1
out=$2
shift 2
here=$(dirname "$0")
mkdir -p "$out"

render() {  # render NAME [OPTION...]: NAME.json to NAME.png
  name=$1
  shift
  "$phong" render "$here/$name.json" -o "$out/$name.png" "$@"
}
compare() {  # compare SCENE IMAGE [OPTION...]: a grid of SCENE.json to IMAGE.png
  scene=$1
  image=$2
  shift 2
  "$phong" compare "$here/$scene.json" -o "$out/$image.png" "$@"
}

# Each term of the equation alone, then their sum.
render terms-emission "$@"
render terms-global-ambient "$@"
render terms-light-ambient "$@"
render terms-diffuse "$@"
render terms-specular "$@"
render terms-all "$@"

# att = 1 / (kc + kl·|LV| + kq·|LV|²), one coefficient at a time.
compare attenuation attenuation-constant --vary 'lights[0].constantAttenuation=1,2,4' "$@"
compare attenuation attenuation-linear --vary 'lights[0].linearAttenuation=0,0.2,0.5,1' "$@"
compare attenuation attenuation-quadratic --vary 'lights[0].quadraticAttenuation=0,0.05,0.2,0.5' "$@"

# The highlight exponent Msh.
compare shininess shininess --vary 'materials.plastic.shininess=1,4,16,64,256' "$@"

# (R·E)^n against (N·H)^4n: the diagonal cells match.
compare phong-vs-blinn phong-vs-blinn --vary lighting=phong,blinn-phong \
  --vary 'materials.plastic.shininess=16,64' --diff "$@"

# Where the model is evaluated, on a coarse and a fine sphere: Gouraud misses the coarse one's highlight.
compare shading shading --vary shading=flat,gouraud,phong "$@"

# N_X renormalised or not (Phong shading).
compare shading normalize --vary normalize=true,false --diff "$@"

# Attributes interpolated perspective-correctly or linearly in screen space, on 2 and on 512 triangles.
compare interpolation interpolation --vary 'objects[0].mesh.subdivisions=1,16' \
  --vary interpolation=perspective,screen --diff "$@"

# Texture maps: the same checkerboard read nearest, bilinear and trilinear (mip-mapped) on a receding floor.
compare textures texture-filters --vary 'materials.floor.textureFilter=nearest,bilinear,trilinear' "$@"

# The lighting models: all seven on one sphere and torus, then each new one with its own parameter.
compare models models --vary lighting=phong,blinn-phong,lambert,oren-nayar,cook-torrance,minnaert,toon "$@"
compare oren-nayar oren-nayar --vary 'materials.clay.sigma=0,0.3,0.6,1.2' --diff "$@"
compare cook-torrance cook-torrance --vary 'materials.metal.f0=0.04,0.5' --vary 'materials.metal.roughness=0.1,0.3,0.6' "$@"
compare minnaert minnaert --vary 'materials.moon.minnaert=1,0.75,0.5' "$@"
compare toon toon --vary 'materials.paint.toonBands=2,3,5' "$@"
