# One typed value of a query answer.
uint8 KIND_NONE = 0         # unbound
uint8 KIND_INT = 1
uint8 KIND_FLOAT = 2
uint8 KIND_STRING = 3       # also IRIs, as text
uint8 KIND_BOOL = 4

uint8 kind
int64 int_value
float64 float_value
string string_value
bool bool_value
