# Placeholder until the service issue lands (wire types and the DDS services).
