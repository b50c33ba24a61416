// Scripted sessions (`phong-view --script FILE`, docs/viewer.md): one step per line, run one per frame,
// so that every step sees the frame its predecessors produced. For tests, demonstrations and measurements.
//
//   set KEY VALUE...       a scene value by key path (phong/scene_edit.h): `set lights[0].diffuse 1 0 0`
//                          (several numbers make an array), `set shading gouraud`, `set camera.fovy 30`
//   view MODE              beauty | ambient | diffuse | specular | emission | normal | depth | split | wipe
//   wipe LEFT RIGHT [X]    the wipe view's two shadings (flat | gouraud | phong) and the divider's column
//   click X Y              explain pixel (X, Y) of the frame, as a mouse click there does
//   explain FILE           write the clicked pixel's explanation as JSON (explanationJson)
//   orbit DX DY | pan DX DY | zoom STEPS      the camera, as a drag of DX, DY pixels or wheel steps
//   drag BUTTON X0 Y0 X1 Y1                   a mouse drag as the window gets it (BUTTON: left, middle,
//                          right, shift-left): orbits, pans, moves a light's handle or the wipe's divider
//   key K                  press a key: R (reset the camera), F (frame all), S (screenshot)
//   light add | light remove I
//   gizmos on|off | progressive on|off
//   open FILE | save FILE | screenshot FILE
//   bench FRAMES           orbit for FRAMES full frames and print the timings as one JSON line
//   wait FRAMES            draw FRAMES frames without doing anything
//   quit
// Blank lines and lines starting with # are skipped.
#pragma once

#include <string>
#include <vector>

namespace phong::view {

struct ScriptStep {
  int line = 0;
  std::string command;
  std::vector<std::string> args;  // the words after the command
  std::string rest;               // the text after the command, trimmed (set: the key and the value)
};

// Reads and checks a script: every command known and given the right number of arguments. Throws
// phong::Error(ErrorCode::Usage) naming the file and the line.
std::vector<ScriptStep> loadScript(const std::string& path);

// "1 0 0" → "[1, 0, 0]" when the value is two or more numbers; any other text trimmed but otherwise
// unchanged (a JSON value or a bare word, as scene_edit.h reads them).
std::string scriptValue(const std::string& text);

}  // namespace phong::view
