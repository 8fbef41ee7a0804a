#pragma once
// Spatial template matching: the signature of an area against the templates of its object. One
// header for all of it; each part has its own.
#include <cbostm/match/classification.hpp>
#include <cbostm/match/object_matcher.hpp>
#include <cbostm/match/ranking.hpp>
#include <cbostm/match/rejection.hpp>
#include <cbostm/match/scoring.hpp>
#include <cbostm/match/site_classifier.hpp>
