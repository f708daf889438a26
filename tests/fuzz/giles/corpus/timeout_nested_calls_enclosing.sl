float outer(float x)
{
    void inner() {
        void innermost() { }
        float c = outer(1);
    }
    return x;
}
