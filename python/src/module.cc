// The extension module behind `import rtlplan`: formulas, automata, specs, the
// deadlock analysis, the task planner (bindings.cc), closed-loop runs, sessions and the
// bridge (runs.cc), and learning (learning.cc), over the same C++ the command line uses.
// Every failure on input from outside is raised as rtlplan.Error (helpers.cc;
// re-exported by the package) with the located diagnostic the CLI prints, and
// `.source`, `.line`, `.column` where the input has them.
#include <pybind11/pybind11.h>

#include "helpers.h"

PYBIND11_MODULE(_rtlplan, m) {
  using namespace rtlplan;
  using namespace rtlplan::python;
  // The classes and functions say they are rtlplan's (rtlplan.Spec, not
  // rtlplan._rtlplan.Spec) in their reprs and in every signature that names them; the
  // module's own name is given back at the end, as the import system expects it.
  const py::object own_name = m.attr("__name__");
  m.attr("__name__") = "rtlplan";
  m.doc() = "rtlplan's C++ core: formulas, automata, specs, the planner, closed-loop runs";
  m.attr("__version__") = RTLPLAN_VERSION;

  InstallErrors(m);
  BindCore(m);
  BindRuns(m);
  BindLearning(m);
  m.attr("__name__") = own_name;
}
