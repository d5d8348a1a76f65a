#include <iostream>

#include "pipeline/stages/stage_list.h"

namespace mg {

Stage make_config_show_command() {
  Stage s;
  s.name = "config-show";
  s.summary = "print the resolved config (also: `motiongpt config show FILE`)";
  s.log_file = false;  // prints only
  s.flags = {{"section", "print only this section", true, ""}};
  s.run = [](const Config& c, const StageArgs& a) {
    std::cout << "# resolved from " << c.source << "\n" << dump_config(c, a.get("section"));
    return 0;
  };
  return s;
}

}  // namespace mg
