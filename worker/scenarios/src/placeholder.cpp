// Replaced by the scenarios as they land.
namespace furrow::scenarios {}
