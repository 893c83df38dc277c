// A stand-in for the real header.
#pragma once
