// The front end's figures are drawn by python/tumbler_plot.py (matplotlib, through
// python/tumbler_io.py): `tumbler plot` and `tumbler sweep collect --plot` run it. Found at
// $TUMBLER_PYTHON_DIR, beside an installed binary (../share/tumbler/python), or in the source tree
// the binary was built from; run by $TUMBLER_PYTHON or /usr/bin/python3 (Debian's, which has h5py
// and matplotlib: scripts/setup.sh).
#pragma once

#include <string>
#include <vector>

namespace app {

std::string plot_script();
// Runs tumbler_plot.py with `args`; throws std::runtime_error naming the command when it fails.
void draw_with_python(const std::vector<std::string>& args);

}  // namespace app
