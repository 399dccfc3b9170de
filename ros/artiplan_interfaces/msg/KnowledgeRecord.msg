# One perception the knowledge base received, whether it took it, and why not.
ObjectState state
bool accepted
string report
