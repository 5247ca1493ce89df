#pragma once
// The registry of experiments, and the list of every thesis experiment ID (implemented or not).
#include <memory>
#include <string>
#include <vector>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments {

struct CatalogueEntry {
  std::string id;
  int chapter;
  std::string measures;
};

// Every experiment ID of REPRODUCTION.md section 13, in thesis order.
const std::vector<CatalogueEntry>& catalogue();

// An experiment of the catalogue: its chapter and what it measures come from the catalogue
// entry, its default config from experiments/configs/<id>.toml (configs.hpp). A subclass
// implements run() only. Adding an experiment: one source file with the subclass and its
// make_ factory, one config file, and one line in experiments/src/builtin_experiments.def.
class CatalogueExperiment : public Experiment {
 public:
  // InvalidArgument if `id` is not in the catalogue or has no embedded config.
  explicit CatalogueExperiment(std::string id);
  std::string id() const final { return entry_.id; }
  int chapter() const final { return entry_.chapter; }
  std::string measures() const final { return entry_.measures; }
  std::string default_config() const final;

 private:
  CatalogueEntry entry_;
};

// Registered (implemented) experiments.
void register_experiment(std::shared_ptr<const Experiment> experiment);
std::shared_ptr<const Experiment> find_experiment(const std::string& id);  // null if none
std::vector<std::shared_ptr<const Experiment>> registered_experiments();    // catalogue order
// Throws InvalidArgument "unknown experiment ID 'x'" (with a close match when there is one),
// or "experiment 'x' is not implemented yet".
std::shared_ptr<const Experiment> require_experiment(const std::string& id);

// Registers the built-in experiments (idempotent). Called by the CLI before any lookup.
void register_builtin_experiments();

}  // namespace rcnav::experiments
