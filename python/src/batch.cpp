// phong.batch's C++ side (bindings.h): the library's job files and runs (phong/batch.h), the same code
// path as `phong batch`.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "phong/batch.h"

namespace phong::python {

void bindBatch(py::module_& m) {
  m.def(
      "_batch_check",
      [](const std::string& jobs) {
        const batch::JobList list = batch::readJobs(jobs);
        py::list ids;
        for (const batch::Job& j : list.jobs) ids.append(py::make_tuple(j.id, j.viewCount()));
        return ids;
      },
      py::arg("jobs"));
  m.def(
      "_batch_run",
      [](const std::string& jobs, const std::string& out, int index, int count, bool resume,
         const std::string& arrays, int threads, std::optional<py::function> progress) {
        batch::RunOptions options;
        options.outputDir = out;
        options.shard = batch::parseShard(std::to_string(index) + "/" + std::to_string(count));
        options.resume = resume;
        if (arrays != "standard" && arrays != "npy")
          throw Error(ErrorCode::Usage, "", "aov_format", "must be \"standard\" or \"npy\", got \"" + arrays + "\"");
        options.arrays = arrays == "npy" ? batch::ArrayFormat::Npy : batch::ArrayFormat::Standard;
        if (threads < 0) throw Error(ErrorCode::Usage, "", "threads", "must be 0 (all cores) or more");
        options.threads = threads;
        if (progress)
          options.progress = [&progress](const batch::Progress& p) {
            py::gil_scoped_acquire gil;
            py::dict d;
            d["done"] = p.done;
            d["total"] = p.total;
            d["rendered"] = p.rendered;
            d["skipped"] = p.skipped;
            d["failed"] = p.failed;
            d["seconds"] = p.seconds;
            d["job"] = p.job;
            (*progress)(d);
          };
        const batch::JobList list = batch::readJobs(jobs);
        batch::Summary s;
        {
          py::gil_scoped_release release;
          s = batch::run(list, options);
        }
        py::dict d;
        d["views"] = s.views;
        d["rendered"] = s.rendered;
        d["skipped"] = s.skipped;
        d["failed"] = s.failed;
        d["seconds"] = s.seconds;
        d["failures"] = s.failures;
        return d;
      },
      py::arg("jobs"), py::arg("out"), py::arg("index"), py::arg("count"), py::arg("resume"), py::arg("arrays"),
      py::arg("threads"), py::arg("progress"));
}

}  // namespace phong::python
