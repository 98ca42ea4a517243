// `icedem schema`: the keys a scenario may contain, from the schema table; `--markdown` prints
// the key tables of docs/scenario-format.md (the document holds exactly these).
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "icedem/scenario/scenario.hpp"
#include "icedem/scenario/schema.hpp"

namespace icedem::cli {

void add_schema_command(CLI::App& app, Action& run) {
  auto* cmd = app.add_subcommand("schema", "Print the keys a scenario may contain");
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown,
                "Print the key tables of docs/scenario-format.md (unit, default, meaning)");
  cmd->callback([&run, markdown] {
    run = [markdown] {
      if (*markdown) {
        std::cout << scenario_detail::markdown_tables();
      } else {
        for (const std::string& key : scenario_keys()) std::cout << key << "\n";
      }
      return 0;
    };
  });
}

}  // namespace icedem::cli
