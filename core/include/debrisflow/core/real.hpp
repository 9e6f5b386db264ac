#pragma once
// Floating-point type of the particle fields. Single precision halves memory traffic in the
// neighbour loops; diagnostics (energy, momentum, body forces) are accumulated in double.
namespace debrisflow {
using Real = float;
}
