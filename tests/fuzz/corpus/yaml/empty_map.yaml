# empty map
{}
