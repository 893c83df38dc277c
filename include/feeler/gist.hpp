// Everything in feeler/gist/: the scene gist and the environment change gate of paper II.G.
#pragma once

#include "feeler/gist/gist_gate.hpp"
#include "feeler/gist/gist_meter.hpp"
