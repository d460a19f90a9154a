#include "commands.h"
namespace pushgrasp::apps { void AddDetectCommand(CLI::App&) {} }
