#pragma once
// Scenario keys of classification cards (/world/cards) and of classify tasks.
#include <map>
#include <memory>
#include <string>

#include "scenarios/config/config.hpp"
#include "scenarios/config/input_files.hpp"
#include "scenarios/config/json_reader.hpp"

namespace mite::scenarios {

std::vector<CardConfig> read_cards(ArrayReader cards, InputFiles& files, Problems& problems);

// The classifier weights one scenario has read, by file: each file is loaded (or refused) once,
// however many robots' tasks name it.
struct LoadedClassifiers {
  std::map<std::string, std::shared_ptr<classify::Classifier>> by_path;
  std::map<std::string, std::string> refused;  // path -> why
};
ClassifyConfig read_classify(ObjectReader& task, InputFiles& files, LoadedClassifiers& loaded,
                             Problems& problems);

}  // namespace mite::scenarios
