// `tumbler verify reduced` (app/cmd_predict.cpp): added under the `verify` subcommand.
#pragma once

namespace CLI { class App; }

namespace app {
void add_verify_reduced(CLI::App& verify_cmd);
}  // namespace app
