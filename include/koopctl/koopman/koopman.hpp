#pragma once
// The koopman module in one include: dictionaries, identification, models, validation.
#include "koopctl/koopman/config.hpp"
#include "koopctl/koopman/dictionary.hpp"
#include "koopctl/koopman/identify.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/koopman/trajectories.hpp"
#include "koopctl/koopman/validate.hpp"
