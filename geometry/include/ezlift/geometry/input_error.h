#pragma once
/// \file input_error.h
/// Deprecated location: InputError is part of the I/O layer, ezlift/io/input_error.h. This
/// header only forwards to it (kept for the sources not yet converted).
#include "ezlift/io/input_error.h"
