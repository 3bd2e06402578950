# owned by the io module
