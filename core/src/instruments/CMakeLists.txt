# Sources of this area are added here (target_sources(probecal_core PRIVATE ...)).
