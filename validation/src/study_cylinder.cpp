// The cylinder of the omega and warm-start studies and its JSON (study_cylinder.hpp).
#include "diskgrav/study_cylinder.hpp"

#include <string>

#include "study_support.hpp"

namespace diskgrav {

using study::require_at_least;
using study::require_positive;

CylindricalOptions StudyCylinder::options() const {
  CylindricalOptions o;
  o.threads = threads;
  o.planner = planner;
  return o;
}

void StudyCylinder::validate() const {
  require_at_least("nr", nr, 4);
  require_at_least("nphi", nphi, 4);
  require_positive("radius", radius);
  require_at_least("threads", threads, 0);
}

nlohmann::json to_json(const StudyCylinder& c) {
  return {{"nr", c.nr},
          {"nphi", c.nphi},
          {"radius", c.radius},
          {"threads", c.threads},
          {"planner", std::string(planner_name(c.planner))}};
}

}  // namespace diskgrav
