// TEMPORARY shim until the checks move (branch checks-h5) is merged.
#pragma once
#include "app/checks.hpp"
namespace navmc::analysis { using app::CheckSpec; }
